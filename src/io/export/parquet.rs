//! Hybrid arcs as Parquet (through the `parquet` crate on rerun's arrow): `t` in seconds
//! (Float64), `j` (Int64), the other columns Float64; the sidecar's JSON is also stored in the
//! file's key-value metadata under `synseek.arc`, so the file describes itself.

use anyhow::Result;
use parquet::arrow::ArrowWriter;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;

use super::arc::ArcTable;

pub fn encode(arc: &ArcTable) -> Result<Vec<u8>> {
    let batch = super::arrow::arc_batch(arc.clone());
    let sidecar = batch.schema().metadata()[super::arrow::ARC_METADATA].clone();
    encode_batch(&batch, vec![KeyValue::new(super::arrow::ARC_METADATA.to_string(), sidecar)])
}

/// One batch as a Parquet file, with `metadata` in the file's key-value metadata (the batch's
/// schema metadata is stored too, as the arrow writer does).
pub fn encode_batch(batch: &super::arrow::RecordBatch, metadata: Vec<KeyValue>) -> Result<Vec<u8>> {
    let props = WriterProperties::builder().set_key_value_metadata((!metadata.is_empty()).then_some(metadata)).build();
    let mut bytes = Vec::new();
    let mut writer = ArrowWriter::try_new(&mut bytes, batch.schema(), Some(props))?;
    writer.write(batch)?;
    writer.close()?;
    Ok(bytes)
}
