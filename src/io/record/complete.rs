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
/// A stream that holds one recording twice (two files of one run concatenated) is refused even
/// with `salvage`: decoded together, every sample would be there twice.
pub fn decode(reader: &mut dyn std::io::Read, config: &ChunkStoreConfig, salvage: bool) -> Result<BTreeMap<StoreId, ChunkStore>> {
    use rerun::external::re_log_encoding::DecoderApp;
    use rerun::log::LogMsg;
    let bytes = read_stream(reader)?;
    let mut stores: BTreeMap<StoreId, ChunkStore> = BTreeMap::new();
    // Every chunk has an id of its own: one met twice in a store is the same data twice.
    let mut seen: std::collections::HashSet<(StoreId, rerun::log::ChunkId)> = std::collections::HashSet::new();
    let mut decoder = DecoderApp::decode_lazy(bytes.as_slice());
    for msg in decoder.by_ref() {
        match msg.context("not a readable Rerun recording")? {
            LogMsg::SetStoreInfo(info) => {
                let id = info.info.store_id.clone();
                stores.entry(id.clone()).or_insert_with(|| ChunkStore::new(id, config.clone()));
            }
            LogMsg::ArrowMsg(id, msg) => {
                let store = stores.get_mut(&id).with_context(|| format!("not a readable Rerun recording: data of a store it never announced ({})", id.recording_id()))?;
                let chunk = rerun::log::Chunk::from_arrow_msg(&msg).context("not a readable Rerun recording: a chunk does not decode")?;
                if !seen.insert((id.clone(), chunk.id())) && id.is_recording() {
                    bail!("it holds recording {} twice, one copy after another (files of one run concatenated?): its samples would be read twice over; give each file on its own", id.recording_id());
                }
                store.insert_chunk(&std::sync::Arc::new(chunk)).context("not a readable Rerun recording: a chunk does not fit its store")?;
            }
            LogMsg::BlueprintActivationCommand(_) => {}
        }
    }
    if stores.is_empty() {
        bail!("not a Rerun recording: it holds no store");
    }
    if !salvage {
        // The stream ends with a stream footer (the last frame a closed stream gets; a stream
        // cut by a single byte breaks it), and every recording has a manifest in a footer.
        if !ends_with_stream_footer(&bytes) {
            bail!("it is not complete: it does not end with a stream footer, which a recording gets when it is closed (the file was cut short, or its writer did not finish)");
        }
        let manifests = decoder.rrd_manifests().map_err(|e| anyhow::anyhow!("it is not complete: its footer is corrupt ({e})"))?;
        check_complete(&manifests, &stores)?;
    }
    Ok(stores)
}

/// Whether `bytes` end with an RRD stream footer: its fixed part, the last 12 bytes, is the
/// format's four-character code, `FOOT` and the number of its entries (after one entry of 20
/// bytes at least; `re_log_encoding::StreamFooter`).
fn ends_with_stream_footer(bytes: &[u8]) -> bool {
    use rerun::external::re_log_encoding::{RRD_FOURCC, StreamFooter};
    let n = bytes.len();
    n >= StreamFooter::ENCODED_SIZE_BYTES && bytes[n - 12..n - 8] == RRD_FOURCC && bytes[n - 8..n - 4] == StreamFooter::RRD_IDENTIFIER
}

/// The bytes of an RRD stream: its first four bytes are checked to be an RRD header before the
/// rest is read (`inspect -` of something that is not a recording stops at once, however long
/// its input), and the rest is read in slices, between which a signal stops the reading.
fn read_stream(reader: &mut dyn std::io::Read) -> Result<Vec<u8>> {
    use rerun::external::re_log_encoding::{OLD_RRD_FOURCC, RRD_FOURCC};
    let mut bytes = Vec::new();
    use std::io::Read as _;
    reader.take(4).read_to_end(&mut bytes).context("cannot read it")?;
    if bytes.len() < 4 || !(bytes[..4] == RRD_FOURCC || OLD_RRD_FOURCC.iter().any(|f| bytes[..4] == *f)) {
        bail!("not a Rerun recording: it does not start with an RRD header (`RRF2`){}", if bytes.is_empty() { " (it is empty)" } else { "" });
    }
    let mut slice = vec![0u8; 1 << 20];
    loop {
        if crate::simulation::interrupt::requested() {
            return Err(crate::simulation::interrupt::Interrupted("stopped while reading the recording".into()).into());
        }
        match reader.read(&mut slice) {
            Ok(0) => return Ok(bytes),
            Ok(n) => bytes.extend_from_slice(&slice[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e).context("cannot read it"),
        }
    }
}

/// Checks that the stream decoded as `stores` is complete: every recording has a manifest in a
/// footer (one per concatenated stream), and every entity the manifests list was decoded.
pub fn check_complete(manifests: &[RawRrdManifest], stores: &BTreeMap<StoreId, ChunkStore>) -> Result<()> {
    if manifests.is_empty() {
        bail!("it is not complete: it has no footer, which a recording gets when it is closed (the file was cut short, or its writer did not finish)");
    }
    for m in manifests {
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
