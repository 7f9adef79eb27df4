//! Where a browser finds the Rerun web viewer that `serve --web` serves beside its control page
//! (see `app::serve`), pointed at the gRPC stream, and the warning for a server that other machines
//! reach. The viewer's HTML, JavaScript and wasm are embedded in the binary by the rerun crate's
//! `web_viewer` feature: nothing is downloaded when it runs.

use std::net::{IpAddr, SocketAddr};

/// The web viewer's default port (the Rerun CLI's), where `serve --web` serves its page.
pub const DEFAULT_WEB_PORT: u16 = re_web_viewer_server::DEFAULT_WEB_VIEWER_SERVER_PORT;

/// The address a browser on this machine uses for a server bound to `addr` (loopback for the
/// unspecified address).
pub fn shown(addr: SocketAddr) -> SocketAddr {
    if addr.ip().is_unspecified() { SocketAddr::new(IpAddr::from([127, 0, 0, 1]), addr.port()) } else { addr }
}

/// `/viewer/?url=STREAM&manifest_url=...`: the viewer's page with the stream's URL
/// percent-encoded as a query value, and its list of examples taken from the server (an empty
/// one) rather than fetched from rerun.io.
pub fn viewer_path(grpc_url: &str) -> String {
    format!("/viewer/?url={}&manifest_url={}", encode(grpc_url), encode("/viewer/examples_manifest.json"))
}

/// `text` percent-encoded as a query value.
fn encode(text: &str) -> String {
    text.bytes().map(|b| if b.is_ascii_alphanumeric() || b"-._~".contains(&b) { (b as char).to_string() } else { format!("%{b:02X}") }).collect()
}

/// The one-line warning for a server reachable from other machines: its gRPC stream (on `port`)
/// has no authentication (the page and the API have the token). None for loopback.
pub fn exposure_warning(ip: IpAddr, port: u16) -> Option<String> {
    if ip.is_loopback() {
        return None;
    }
    Some(format!(
        "synseek: warning: serving on {ip}: the gRPC stream on port {} is without authentication (anyone who reaches it can watch the runs; the page and the API need the token); prefer the default --bind 127.0.0.1 and an SSH tunnel",
        port
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_url_carries_the_stream_encoded() {
        let web: SocketAddr = "127.0.0.1:9090".parse().unwrap();
        assert_eq!(
            format!("http://{web}{}", viewer_path("rerun+http://127.0.0.1:9876/proxy")),
            "http://127.0.0.1:9090/viewer/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A9876%2Fproxy&manifest_url=%2Fviewer%2Fexamples_manifest.json"
        );
        assert_eq!(shown("0.0.0.0:9090".parse().unwrap()), web);
    }

    #[test]
    fn only_a_non_loopback_bind_is_warned_about() {
        assert!(exposure_warning("127.0.0.1".parse().unwrap(), 9876).is_none());
        assert!(exposure_warning("::1".parse().unwrap(), 9876).is_none());
        let w = exposure_warning("0.0.0.0".parse().unwrap(), 9876).unwrap();
        assert!(w.contains("without authentication") && w.contains("port 9876") && !w.contains('\n'), "{w}");
    }
}
