//! `serve --web` without a browser: the printed URL names the stream, the page and the viewer's
//! wasm come from the binary itself (nothing is fetched from elsewhere), and a bind address other
//! than loopback is warned about in one line. The browser itself is tests/web/browser.sh.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_synseek");

use crate::free_port;

/// An HTTP/1.0 GET of `path` on loopback `port`: the status line's code and the body.
fn get(port: u16, path: &str) -> (u16, Vec<u8>) {
    let (code, _, body) = crate::server::http(port, "GET", path, &[], b"");
    (code, body)
}

#[test]
fn serve_web_prints_the_viewer_url_and_serves_the_viewer_from_the_binary() {
    let (grpc, web) = (free_port(), free_port());
    let (child, said, _out) = crate::serve_until_done(&["circle", "--t-end", "2", "--web", "--port", &grpc.to_string(), "--web-port", &web.to_string()]);
    let url = format!("http://127.0.0.1:{web}/viewer/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{grpc}%2Fproxy&manifest_url=%2Fviewer%2Fexamples_manifest.json");
    assert!(said.contains(&format!("web viewer: open {url} in a browser")), "{said}");
    assert!(said.contains(&format!("control page: open http://127.0.0.1:{web}/ in a browser")), "{said}");

    let (code, page) = get(web, "/viewer/");
    assert_eq!(code, 200);
    assert!(String::from_utf8_lossy(&page).contains("re_viewer.js"), "the page loads the viewer");
    let (code, wasm) = get(web, "/viewer/re_viewer_bg.wasm");
    assert_eq!(code, 200);
    assert_eq!(&wasm[..4], b"\0asm", "the viewer's wasm module");
    assert!(wasm.len() > 1 << 20, "the whole viewer ({} bytes), embedded in the binary", wasm.len());

    let (code, err) = crate::interrupt_and_wait(child);
    assert_eq!(code, Some(0), "{err}");
    assert!(!err.contains("warning"), "loopback is not warned about: {err}");
}

#[test]
fn serve_beyond_loopback_warns_in_one_line_that_there_is_no_authentication() {
    let grpc = free_port();
    let (child, _, _out) = crate::serve_until_done(&["circle", "--t-end", "1", "--controllers", "hybrid", "--bind", "0.0.0.0", "--port", &grpc.to_string()]);
    let (code, err) = crate::interrupt_and_wait(child);
    assert_eq!(code, Some(0), "{err}");
    let warnings: Vec<&str> = err.lines().filter(|l| l.contains("without authentication")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(warnings[0].contains("0.0.0.0") && warnings[0].contains("SSH tunnel"), "{}", warnings[0]);
    let o = Command::new(BIN).args(["serve", "circle", "--web", "--web-port", "0"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
}
