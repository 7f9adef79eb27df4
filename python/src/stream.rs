//! A table handed to Python through the Arrow C stream interface (the PyCapsule protocol
//! `__arrow_c_stream__`): pyarrow, polars and pandas import it without a copy per row.

use pyo3::prelude::*;
use pyo3::types::PyCapsule;
use synseek::io::export::arrow::RecordBatch;
use synseek::rerun::external::arrow::array::RecordBatchIterator;
use synseek::rerun::external::arrow::ffi_stream::FFI_ArrowArrayStream;

/// One record batch, exported as often as a consumer asks (each export shares its buffers).
#[pyclass(frozen, module = "synseek._synseek")]
pub struct ArrowStream {
    batch: RecordBatch,
}

impl ArrowStream {
    pub fn new(batch: RecordBatch) -> Self {
        ArrowStream { batch }
    }
}

#[pymethods]
impl ArrowStream {
    /// The Arrow PyCapsule stream protocol; `requested_schema` is ignored (the consumer casts).
    #[pyo3(signature = (requested_schema = None))]
    fn __arrow_c_stream__<'py>(&self, py: Python<'py>, requested_schema: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyCapsule>> {
        let _ = requested_schema;
        let schema = self.batch.schema();
        let reader = RecordBatchIterator::new(vec![Ok(self.batch.clone())], schema);
        // The capsule owns the stream; the consumer moves it out (its release is then null, so
        // dropping the capsule's copy does nothing), or dropping it releases the stream.
        PyCapsule::new_with_value(py, FFI_ArrowArrayStream::new(Box::new(reader)), c"arrow_array_stream")
    }

    /// The number of rows.
    fn __len__(&self) -> usize {
        self.batch.num_rows()
    }
}
