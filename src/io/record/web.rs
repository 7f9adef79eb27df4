//! The Rerun web viewer, served over HTTP by synseek itself next to the gRPC stream of `serve`, so
//! that any browser that reaches both ports shows the runs (Rerun's own convention for headless
//! machines). The viewer's HTML, JavaScript and wasm are embedded in the binary by the rerun crate's
//! `web_viewer` feature: nothing is downloaded when it runs.

use std::net::{IpAddr, SocketAddr};

use anyhow::{Context, Result};
use rerun::web_viewer::WebViewerConfig;

/// The web viewer's default port (the Rerun CLI's).
pub const DEFAULT_WEB_PORT: u16 = re_web_viewer_server::DEFAULT_WEB_VIEWER_SERVER_PORT;

/// A running web viewer; dropping it stops its HTTP server.
pub struct WebViewer {
    _server: re_web_viewer_server::WebViewerServer,
    /// The page to open, with the stream it shows (`?url=`) filled in.
    pub url: String,
}

/// Serves the web viewer on `ip:port`, pointed at the gRPC stream `grpc_url`
/// (`rerun+http://HOST:PORT/proxy`).
pub fn host(ip: IpAddr, port: u16, grpc_url: &str) -> Result<WebViewer> {
    let addr = SocketAddr::new(ip, port);
    let server = WebViewerConfig {
        bind_ip: ip.to_string(),
        web_port: re_web_viewer_server::WebViewerServerPort(port),
        connect_to: vec![grpc_url.to_string()],
        open_browser: false, // a headless machine has no browser; the URL is printed instead
        ..WebViewerConfig::default()
    }
    .host_web_viewer()
    .with_context(|| format!("cannot serve the web viewer on {addr}"))?;
    Ok(WebViewer { url: page_url(&shown(addr), grpc_url), _server: server })
}

/// The address a browser on this machine uses for a server bound to `addr` (loopback for the
/// unspecified address).
pub fn shown(addr: SocketAddr) -> SocketAddr {
    if addr.ip().is_unspecified() { SocketAddr::new(IpAddr::from([127, 0, 0, 1]), addr.port()) } else { addr }
}

/// `http://ADDR/?url=STREAM`, with the stream's URL percent-encoded as a query value.
pub fn page_url(web: &SocketAddr, grpc_url: &str) -> String {
    let encoded: String = grpc_url
        .bytes()
        .map(|b| if b.is_ascii_alphanumeric() || b"-._~".contains(&b) { (b as char).to_string() } else { format!("%{b:02X}") })
        .collect();
    format!("http://{web}/?url={encoded}")
}

/// The one-line warning for a server reachable from other machines: the stream and the viewer
/// have no authentication. None for loopback.
pub fn exposure_warning(ip: IpAddr, ports: &[u16]) -> Option<String> {
    if ip.is_loopback() {
        return None;
    }
    let ports: Vec<String> = ports.iter().map(|p| p.to_string()).collect();
    Some(format!(
        "synseek: warning: serving on {ip} without authentication: anyone who reaches port(s) {} can watch the runs; prefer the default --bind 127.0.0.1 and an SSH tunnel",
        ports.join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_url_carries_the_stream_encoded() {
        let web: SocketAddr = "127.0.0.1:9090".parse().unwrap();
        assert_eq!(
            page_url(&web, "rerun+http://127.0.0.1:9876/proxy"),
            "http://127.0.0.1:9090/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A9876%2Fproxy"
        );
        assert_eq!(shown("0.0.0.0:9090".parse().unwrap()), web);
    }

    #[test]
    fn only_a_non_loopback_bind_is_warned_about() {
        assert!(exposure_warning("127.0.0.1".parse().unwrap(), &[9876]).is_none());
        assert!(exposure_warning("::1".parse().unwrap(), &[9876]).is_none());
        let w = exposure_warning("0.0.0.0".parse().unwrap(), &[9876, 9090]).unwrap();
        assert!(w.contains("without authentication") && w.contains("9876, 9090") && !w.contains('\n'), "{w}");
    }
}
