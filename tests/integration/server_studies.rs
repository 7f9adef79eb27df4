//! Studies over HTTP (`POST /api/studies`) against a real `synseek serve --web`: a grid study
//! runs to the same files `synseek sweep grid` writes with the same settings, while a Monte Carlo
//! submitted beside it is cancelled mid-way (it ends cancelled and writes nothing, the grid goes
//! on); bad input is refused naming the field, and nothing runs.

use std::time::{Duration, Instant};

use serde_json::{Value, json};

use crate::server::Server;

/// Polls a study until `until(status)`.
fn wait(server: &Server, id: &str, until: impl Fn(&Value) -> bool) -> Value {
    let start = Instant::now();
    loop {
        let (code, study) = server.json("GET", &format!("/api/studies/{id}"), None);
        assert_eq!(code, 200, "{study}");
        if until(&study) {
            return study;
        }
        assert!(start.elapsed() < Duration::from_secs(300), "study {id} stays {}", study["status"]);
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn a_grid_study_runs_as_sweep_grid_while_another_study_is_cancelled() {
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(&out.path().join("serve"), &["--jobs", "2"]);
    // Long enough to be cancelled mid-way: 20,000 starts of the circle (about 2 x 10^9 steps).
    let (code, mc) = server.json("POST", "/api/studies", Some(json!({"kind": "monte-carlo", "scenario": "circle", "runs": 20000})));
    assert_eq!(code, 202, "{mc}");
    let mc_id = mc["id"].as_str().unwrap().to_string();
    assert_eq!((mc["total"].as_u64(), mc["status"].as_str()), (Some(20000), Some("queued")));
    let grid = json!({"kind": "grid", "scenario": "circle", "vary": ["perturbation.amplitude=2,4", "perturbation.radius=0.2,0.4"], "seeds": [1, 2, 3], "controllers": ["nonhybrid", "hybrid"]});
    let (code, g) = server.json("POST", "/api/studies", Some(grid));
    assert_eq!(code, 202, "{g}");
    let grid_id = g["id"].as_str().unwrap().to_string();
    assert_eq!((g["cells"].as_u64(), g["total"].as_u64()), (Some(4), Some(12)), "4 cells of 3 seeds");

    // The Monte Carlo makes progress, then is cancelled.
    let running = wait(&server, &mc_id, |s| s["status"] == "running" && s["done"].as_u64() > Some(0));
    assert!(running["done"].as_u64() < Some(20000), "{running}");
    let (code, _) = server.json("DELETE", &format!("/api/studies/{mc_id}"), None);
    assert_eq!(code, 202);
    let cancelled = wait(&server, &mc_id, |s| s["status"] != "running");
    assert_eq!(cancelled["status"], "cancelled", "{cancelled}");
    assert_eq!(cancelled["files"], json!({}), "a study cut short writes nothing: {cancelled}");
    let (code, again) = server.json("DELETE", &format!("/api/studies/{mc_id}"), None);
    assert_eq!(code, 409, "an ended study cannot be cancelled: {again}");

    // The grid goes on to its end, and its files are those of `sweep grid`.
    let done = wait(&server, &grid_id, |s| s["status"] != "running" && s["status"] != "queued");
    assert_eq!(done["status"], "done", "{done}");
    assert_eq!(done["done"], 12);
    let files: Vec<&String> = done["files"].as_object().unwrap().keys().collect();
    for want in ["circle.grid.csv", "circle.grid.json", "circle.grid.parquet", "circle.grid.hybrid.svg", "circle.grid.nonhybrid.svg"] {
        assert!(files.iter().any(|f| *f == want), "{want} in {files:?}");
    }
    let cli = out.path().join("cli");
    let o = crate::synseek_in(
        &[
            "sweep",
            "grid",
            "circle",
            "--vary",
            "perturbation.amplitude=2,4",
            "--vary",
            "perturbation.radius=0.2,0.4",
            "--seeds",
            "1..3",
            "--controllers",
            "nonhybrid,hybrid",
            "--out",
            cli.to_str().unwrap(),
        ],
        out.path(),
    );
    assert!(o.status.success(), "{}", crate::stderr_of(&o));
    for name in ["circle.grid.csv", "circle.grid.json"] {
        let (code, _, served) = server.call("GET", &format!("/api/studies/{grid_id}/files/{name}"), &[], b"");
        assert_eq!(code, 200, "{name}");
        assert_eq!(served, std::fs::read(cli.join(name)).unwrap(), "{name}: the server's and the command line's");
    }
    assert_eq!(server.call("GET", &format!("/api/studies/{grid_id}/files/request.json"), &[], b"").0, 404, "only the study's own files are served");
    assert_eq!(server.call("GET", &format!("/api/studies/{grid_id}/files/..%2Fx"), &[], b"").0, 404);
    assert_eq!(server.call("GET", &format!("/api/studies/{mc_id}/files/circle.monte-carlo.csv"), &[], b"").0, 404);

    // Listed newest first.
    let (_, list) = server.json("GET", "/api/studies", None);
    let ids: Vec<&str> = list["studies"].as_array().unwrap().iter().map(|s| s["id"].as_str().unwrap()).collect();
    assert_eq!(ids, [grid_id.as_str(), mc_id.as_str()]);
    let (code, err) = server.stop();
    assert_eq!(code, Some(0), "{err}");

    // A restarted server lists them as they ended.
    let server = Server::start(&out.path().join("serve"), &[]);
    let (_, s) = server.json("GET", &format!("/api/studies/{grid_id}"), None);
    assert_eq!((s["status"].as_str(), s["done"].as_u64()), (Some("done"), Some(12)));
    let (_, s) = server.json("GET", &format!("/api/studies/{mc_id}"), None);
    assert_eq!(s["status"], "cancelled");
}

#[test]
fn bad_studies_are_refused_naming_the_field_and_nothing_runs() {
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &["--max-study-steps", "100000000"]);
    for (body, field) in [
        (json!({"kind": "grid", "scenario": "circle", "vary": ["perturbation.radius=0.2:0.4:0"], "seeds": [1]}), "perturbation.radius"),
        (json!({"kind": "grid", "scenario": "circle", "vary": ["nope=1,2"], "seeds": [1]}), "nope"),
        (json!({"kind": "monte-carlo", "scenario": "circle", "runs": 5, "start": "ball:bad:-1"}), "start"),
        (json!({"kind": "monte-carlo", "scenario": "circle", "runs": 5, "start": "file:/etc/passwd"}), "start"),
        (json!({"kind": "monte-carlo", "scenario": "circle", "runs": 100000}), "--max-study-steps"),
        (json!({"kind": "eps", "scenario": "circle", "factors": [0]}), "factor"),
        (json!({"kind": "noise", "scenario": "circle", "seeds": [1]}), "seeds"),
        (json!({"kind": "walk", "scenario": "circle"}), "kind"),
    ] {
        let (code, e) = server.json("POST", "/api/studies", Some(body.clone()));
        assert_eq!(code, 400, "{body}: {e}");
        assert!(e["error"].as_str().unwrap().contains(field), "{body}: {e}");
    }
    let (code, _, _) = server.call("POST", "/api/studies", &[("Content-Type", "text/plain")], b"{}");
    assert_eq!(code, 415);
    let (_, list) = server.json("GET", "/api/studies", None);
    assert_eq!(list["studies"], json!([]), "nothing was accepted");
    assert_eq!(server.json("GET", "/api/studies/s000001", None).0, 404);
    assert_eq!(server.json("GET", "/api/studies/x", None).0, 404);
}
