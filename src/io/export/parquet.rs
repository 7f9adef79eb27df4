//! Hybrid arcs as Parquet (through the `parquet` crate on rerun's arrow): `t` in seconds
//! (Float64), `j` (Int64), the other columns Float64; the sidecar's JSON is also stored in the
//! file's key-value metadata under `synseek.arc`, so the file describes itself.

use std::sync::Arc;

use anyhow::Result;
use parquet::arrow::ArrowWriter;
use parquet::file::properties::WriterProperties;
use parquet::file::metadata::KeyValue;
use rerun::external::arrow::array::{ArrayRef, Float64Array, Int64Array, RecordBatch};
use rerun::external::arrow::datatypes::{DataType, Field, Schema};

use super::arc::ArcTable;

pub fn encode(arc: &ArcTable) -> Result<Vec<u8>> {
    let mut fields = vec![Field::new("t", DataType::Float64, false), Field::new("j", DataType::Int64, false)];
    let mut arrays: Vec<ArrayRef> = vec![
        Arc::new(Float64Array::from_iter_values((0..arc.rows()).map(|k| arc.t(k)))),
        Arc::new(Int64Array::from(arc.j.clone())),
    ];
    for c in &arc.columns {
        fields.push(Field::new(&c.name, DataType::Float64, false));
        arrays.push(Arc::new(Float64Array::from(c.values.clone())));
    }
    let schema = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(schema.clone(), arrays)?;
    let sidecar = serde_json::to_string(&arc.sidecar())?;
    let props = WriterProperties::builder().set_key_value_metadata(Some(vec![KeyValue::new("synseek.arc".to_string(), sidecar)])).build();
    let mut bytes = Vec::new();
    let mut writer = ArrowWriter::try_new(&mut bytes, schema, Some(props))?;
    writer.write(&batch)?;
    writer.close()?;
    Ok(bytes)
}
