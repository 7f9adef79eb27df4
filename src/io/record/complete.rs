//! Whether a recording is whole: the stream's footer (written last, when the recording was
//! closed) is present and its checksums match, and every entity its manifests list was decoded.
//! A file cut short loses its footer; a reader that only decodes what it finds would call half a
//! recording a recording.

use std::collections::{BTreeMap, BTreeSet};

use anyhow::{Context, Result, bail};
use rerun::external::re_log_encoding::RawRrdManifest;
use rerun::{ChunkStore, ChunkStoreConfig, StoreId};

/// Every store of the RRD stream read from `reader`, decoded with `config`; the stream is checked
/// to be complete ([`check_complete`]) unless `salvage` asks for what it holds as far as it goes.
pub fn decode(reader: &mut dyn std::io::Read, config: &ChunkStoreConfig, salvage: bool) -> Result<BTreeMap<StoreId, ChunkStore>> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes).context("cannot read it")?;
    let stores = ChunkStore::from_rrd_reader(config, &mut bytes.as_slice()).context("not a readable Rerun recording")?;
    if stores.is_empty() {
        bail!("not a Rerun recording: it holds no store");
    }
    if !salvage {
        check_complete(&bytes, &stores)?;
    }
    Ok(stores)
}

/// Checks that `bytes`, decoded as `stores`, is a complete recording stream.
pub fn check_complete(bytes: &[u8], stores: &BTreeMap<StoreId, ChunkStore>) -> Result<()> {
    let manifests = match RawRrdManifest::from_rrd_bytes(bytes) {
        Ok(m) => m,
        Err(e) => bail!("it is not complete: its footer is corrupt ({e})"),
    };
    if manifests.is_empty() {
        bail!("it is not complete: it has no footer, which a recording gets when it is closed (the file was cut short, or its writer did not finish)");
    }
    for m in &manifests {
        let listed: BTreeSet<String> = m.col_chunk_entity_path().map(|it| it.map(|e| e.to_string()).collect()).unwrap_or_default();
        let decoded: BTreeSet<String> = stores.get(&m.store_id).map(|s| s.all_entities().iter().map(|e| e.to_string()).collect()).unwrap_or_default();
        let missing: Vec<&String> = listed.difference(&decoded).collect();
        if !missing.is_empty() {
            let shown: Vec<&str> = missing.iter().take(5).map(|s| s.as_str()).collect();
            bail!("it is not complete: {} of the {} entities its manifest lists are missing (e.g. {})", missing.len(), listed.len(), shown.join(", "));
        }
    }
    for id in stores.keys().filter(|id| id.is_recording()) {
        if !manifests.iter().any(|m| &m.store_id == id) {
            bail!("it is not complete: recording {} has no manifest in the footer", id.recording_id());
        }
    }
    Ok(())
}
