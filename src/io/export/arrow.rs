//! Tables as Arrow record batches: a hybrid arc (the columns of the Parquet export, the sidecar in
//! the schema's metadata under `synseek.arc`) and the studies' per-run tables (the columns of their
//! CSV files, in the same order). A batch crosses into other runtimes (pyarrow, polars) through
//! the Arrow C data interface without a copy per row.

use std::collections::HashMap;
use std::sync::Arc;

pub use rerun::external::arrow::array::RecordBatch;
use rerun::external::arrow::array::{Array as _, ArrayRef, BooleanArray, Float64Array, Int64Array, ListArray, StringArray, UInt64Array};
use rerun::external::arrow::datatypes::{DataType, Field, Float64Type, Schema};

use super::arc::ArcTable;

/// The schema metadata key of an arc's sidecar (JSON).
pub const ARC_METADATA: &str = "synseek.arc";

/// `arc` as one batch: `t` in seconds (Float64; `t_ns / 1e9` correctly rounded, so it equals the
/// CSV's nine-decimal `t` parsed), `j` (Int64), the other columns Float64. The columns' values are
/// moved, not copied.
pub fn arc_batch(arc: ArcTable) -> RecordBatch {
    let sidecar = serde_json::to_string(&arc.sidecar()).expect("plain JSON values");
    let mut table = Columns::default().f64("t", (0..arc.rows()).map(|k| arc.t(k)));
    table.push(Field::new("j", DataType::Int64, false), Arc::new(Int64Array::from(arc.j)));
    for c in arc.columns {
        table.push(Field::new(c.name, DataType::Float64, false), Arc::new(Float64Array::from(c.values)));
    }
    table.finish([(ARC_METADATA.to_string(), sidecar)].into())
}

/// A batch being built column by column (the studies' tables).
#[derive(Default)]
pub struct Columns {
    fields: Vec<Field>,
    arrays: Vec<ArrayRef>,
}

impl Columns {
    fn push(&mut self, field: Field, array: ArrayRef) {
        self.fields.push(field);
        self.arrays.push(array);
    }

    /// A Float64 column.
    pub fn f64(mut self, name: &str, values: impl IntoIterator<Item = f64>) -> Self {
        self.push(Field::new(name, DataType::Float64, false), Arc::new(Float64Array::from_iter_values(values)));
        self
    }

    /// A Float64 column with missing values (null).
    pub fn opt_f64(mut self, name: &str, values: impl IntoIterator<Item = Option<f64>>) -> Self {
        self.push(Field::new(name, DataType::Float64, true), Arc::new(values.into_iter().collect::<Float64Array>()));
        self
    }

    /// A UInt64 column (indices, seeds, counts).
    pub fn u64(mut self, name: &str, values: impl IntoIterator<Item = u64>) -> Self {
        self.push(Field::new(name, DataType::UInt64, false), Arc::new(UInt64Array::from_iter_values(values)));
        self
    }

    /// A Boolean column.
    pub fn bool(mut self, name: &str, values: impl IntoIterator<Item = bool>) -> Self {
        self.push(Field::new(name, DataType::Boolean, false), Arc::new(values.into_iter().map(Some).collect::<BooleanArray>()));
        self
    }

    /// A UTF-8 column.
    pub fn str<S: AsRef<str>>(mut self, name: &str, values: impl IntoIterator<Item = S>) -> Self {
        self.push(Field::new(name, DataType::Utf8, false), Arc::new(StringArray::from_iter_values(values)));
        self
    }

    /// A column of Float64 lists (a point on the manifold per row).
    pub fn list_f64<'a>(mut self, name: &str, values: impl IntoIterator<Item = &'a [f64]>) -> Self {
        let list = ListArray::from_iter_primitive::<Float64Type, _, _>(values.into_iter().map(|v| Some(v.iter().copied().map(Some))));
        self.push(Field::new(name, list.data_type().clone(), false), Arc::new(list));
        self
    }

    /// The batch, with `metadata` on its schema.
    pub fn finish(self, metadata: HashMap<String, String>) -> RecordBatch {
        let schema = Arc::new(Schema::new_with_metadata(self.fields, metadata));
        RecordBatch::try_new(schema, self.arrays).expect("columns of one length, as built")
    }

    /// The column names so far.
    pub fn names(&self) -> Vec<&str> {
        self.fields.iter().map(|f| f.name().as_str()).collect()
    }
}
