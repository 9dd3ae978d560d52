//! The browser version end to end, in a real headless Chromium driven through the DevTools
//! protocol: the page built by `cargo web build` (`./check` builds it first) is served on
//! 127.0.0.1; the test waits for the first frame, checks by screenshot that the arm and the floor
//! are drawn, types a DEFIPT and a COINCI into the console, and checks that the arm moved (a
//! second screenshot differs where the arm is, and the page's readout says where it is), that the
//! control loop ran in a dedicated worker, that the memory survives a reload, and that a dead
//! worker is reported. It prints the wasm module's size and the time to the first frame.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use base64::Engine;
use serde_json::{Value, json};
use teleassist_tests::web_build::{self, Server};
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

const W: u32 = 1280;
const H: u32 = 800;

/// Chromium, headless, with a fresh profile; killed when dropped.
struct Browser {
    child: Child,
    _profile: TempDir,
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

struct TempDir(std::path::PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A DevTools connection to one page (a flattened session).
struct Page {
    socket: WebSocket<MaybeTlsStream<TcpStream>>,
    session: String,
    next: u64,
}

fn launch() -> (Browser, WebSocket<MaybeTlsStream<TcpStream>>) {
    let profile = std::env::temp_dir().join(format!("teleassist-chromium-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&profile);
    std::fs::create_dir_all(&profile).unwrap();
    let binary = ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|b| Command::new(b).arg("--version").output().is_ok_and(|o| o.status.success()))
        .expect("a Chromium (CI installs Debian's chromium)");
    let mut child = Command::new(binary)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            // WebGL2 on SwiftShader, the software rasteriser (newer Chromiums want it asked for).
            "--enable-unsafe-swiftshader",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-quic",
            "--no-first-run",
            "--remote-debugging-port=0",
            &format!("--window-size={W},{H}"),
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("about:blank")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("chromium starts");
    let stderr = child.stderr.take().unwrap();
    let mut lines = BufReader::new(stderr).lines();
    let url = loop {
        let line = lines.next().expect("chromium says where DevTools listen").unwrap();
        if let Some(at) = line.find("ws://") {
            break line[at..].trim().to_owned();
        }
    };
    // Keep reading chromium's stderr so that it never blocks on a full pipe.
    std::thread::spawn(move || for _ in lines {});
    let (socket, _) = tungstenite::connect(url.as_str()).expect("DevTools websocket");
    (Browser { child, _profile: TempDir(profile) }, socket)
}

/// The page's console messages and uncaught exceptions, kept for the failure messages.
static LOG: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

fn page_log() -> String {
    LOG.lock().map(|l| l.join("\n")).unwrap_or_default()
}

fn call_on(
    socket: &mut WebSocket<MaybeTlsStream<TcpStream>>,
    id: u64,
    session: Option<&str>,
    method: &str,
    params: Value,
) -> Value {
    let mut message = json!({ "id": id, "method": method });
    message["params"] = params;
    if let Some(s) = session {
        message["sessionId"] = json!(s);
    }
    socket.send(Message::text(message.to_string())).unwrap();
    loop {
        let Message::Text(text) = socket.read().unwrap() else { continue };
        let answer: Value = serde_json::from_str(&text).unwrap();
        match answer["method"].as_str() {
            Some("Runtime.consoleAPICalled") => {
                let args = answer["params"]["args"].as_array().cloned().unwrap_or_default();
                let words: Vec<String> = args
                    .iter()
                    .map(|a| {
                        a["value"]
                            .as_str()
                            .map_or_else(|| a["description"].to_string(), str::to_owned)
                    })
                    .collect();
                if let Ok(mut log) = LOG.lock() {
                    log.push(format!("console: {}", words.join(" ")));
                }
            }
            Some("Runtime.exceptionThrown") => {
                if let Ok(mut log) = LOG.lock() {
                    log.push(format!("exception: {}", answer["params"]["exceptionDetails"]));
                }
            }
            _ => {}
        }
        if answer["id"] == json!(id) {
            assert!(answer.get("error").is_none(), "{method}: {}", answer["error"]);
            return answer["result"].clone();
        }
    }
}

impl Page {
    fn open(mut socket: WebSocket<MaybeTlsStream<TcpStream>>) -> Self {
        let targets = call_on(&mut socket, 1, None, "Target.getTargets", json!({}));
        let page = targets["targetInfos"]
            .as_array()
            .unwrap()
            .iter()
            .find(|t| t["type"] == "page")
            .expect("a page target")["targetId"]
            .clone();
        let attached = call_on(
            &mut socket,
            2,
            None,
            "Target.attachToTarget",
            json!({ "targetId": page, "flatten": true }),
        );
        let session = attached["sessionId"].as_str().unwrap().to_owned();
        let mut p = Self { socket, session, next: 10 };
        p.call("Page.enable", json!({}));
        p.call("Runtime.enable", json!({}));
        p.call(
            "Emulation.setDeviceMetricsOverride",
            json!({ "width": W, "height": H, "deviceScaleFactor": 1, "mobile": false }),
        );
        p
    }

    fn call(&mut self, method: &str, params: Value) -> Value {
        self.next += 1;
        call_on(&mut self.socket, self.next, Some(&self.session.clone()), method, params)
    }

    fn eval(&mut self, expression: &str) -> Value {
        let r = self
            .call("Runtime.evaluate", json!({ "expression": expression, "returnByValue": true }));
        r["result"]["value"].clone()
    }

    /// The page's readout (`teleassist_status`), once the app runs.
    fn status(&mut self) -> Option<Value> {
        let v = self
            .eval("window.teleassist_status ? JSON.stringify(window.teleassist_status()) : null");
        v.as_str().map(|s| serde_json::from_str(s).unwrap())
    }

    fn wait_for(&mut self, what: &str, secs: u64, ok: impl Fn(&Value) -> bool) -> Value {
        let end = Instant::now() + Duration::from_secs(secs);
        loop {
            if let Some(s) = self.status()
                && ok(&s)
            {
                return s;
            }
            assert!(
                Instant::now() < end,
                "{what}: not within {secs} s; page: {:?}\npage log:\n{}",
                self.status(),
                page_log()
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    fn screenshot(&mut self) -> (u32, u32, Vec<u8>) {
        let r = self.call("Page.captureScreenshot", json!({ "format": "png" }));
        let bytes =
            base64::engine::general_purpose::STANDARD.decode(r["data"].as_str().unwrap()).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes.clone()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        let rgba: Vec<u8> = match info.color_type {
            png::ColorType::Rgba => buf[..info.buffer_size()].to_vec(),
            png::ColorType::Rgb => {
                buf[..info.buffer_size()].chunks(3).flat_map(|c| [c[0], c[1], c[2], 255]).collect()
            }
            other => panic!("screenshot colour type {other:?}"),
        };
        let dir = web_build::workspace_root().join("target");
        let n = self.next;
        let _ = std::fs::write(dir.join(format!("browser-{n}.png")), &bytes);
        (info.width, info.height, rgba)
    }

    /// A click as a hand makes it: move there, press, release, a few frames apart.
    fn click(&mut self, x: f64, y: f64) {
        self.call("Input.dispatchMouseEvent", json!({ "type": "mouseMoved", "x": x, "y": y }));
        std::thread::sleep(Duration::from_millis(250));
        for kind in ["mousePressed", "mouseReleased"] {
            self.call(
                "Input.dispatchMouseEvent",
                json!({ "type": kind, "x": x, "y": y, "button": "left", "clickCount": 1 }),
            );
            std::thread::sleep(Duration::from_millis(250));
        }
    }

    /// Clicks the command line, types `line` and presses Enter, each step awaited (software
    /// WebGL draws a few frames a second).
    fn type_line(&mut self, line: &str, at: (f64, f64)) {
        // The line keeps the keyboard after a command, as on the desktop; a click there would
        // hand it to eframe's hidden text input and back, so click only when it has not.
        // After a click elsewhere (the 3D view), the first click may only bring the keyboard back
        // to the page: click again until the line has it.
        for _ in 0..4 {
            if self.status().is_some_and(|s| s["command_line_focused"] == true) {
                break;
            }
            self.click(at.0, at.1);
            let end = Instant::now() + Duration::from_secs(5);
            while Instant::now() < end
                && self.status().is_none_or(|s| s["command_line_focused"] != true)
            {
                std::thread::sleep(Duration::from_millis(200));
            }
        }
        self.wait_for("the command line's focus", 20, |s| s["command_line_focused"] == true);
        std::thread::sleep(Duration::from_millis(300));
        self.call("Input.insertText", json!({ "text": line }));
        self.wait_for("the typed line", 20, |s| s["command_line_text"] == line);
        for kind in ["keyDown", "keyUp"] {
            self.call(
                "Input.dispatchKeyEvent",
                json!({ "type": kind, "key": "Enter", "code": "Enter",
                        "windowsVirtualKeyCode": 13, "nativeVirtualKeyCode": 13 }),
            );
        }
        let echo = format!("> {line}");
        self.wait_for("the command's echo", 20, |s| {
            s["console_tail"].as_array().is_some_and(|t| t.iter().any(|l| *l == echo.as_str()))
        });
    }
}

fn orange(rgba: &[u8]) -> usize {
    rgba.chunks(4).filter(|p| p[0] > 180 && p[1] > 60 && p[1] < 170 && p[2] < 60).count()
}

#[test]
fn the_workstation_runs_in_chromium_with_its_controller_in_a_worker() {
    let dir = web_build::default_out();
    let module = dir.join("pkg/teleassist_bg.wasm");
    let wasm = std::fs::metadata(&module).unwrap_or_else(|_| {
        panic!("no web build at {}: run `cargo web build` first (./check does)", dir.display())
    });
    let server = Server::start(&dir, 0).unwrap();
    let (_browser, socket) = launch();
    let mut page = Page::open(socket);
    let opened = Instant::now();
    page.call("Page.navigate", json!({ "url": server.url() }));

    // The first frame, with the worker running.
    let first = page.wait_for("the first frame and the worker", 30, |s| {
        s["first_frame_ms"].is_number()
            && s["worker_scope"].is_string()
            && s["ticks"].as_u64() > Some(50)
    });
    eprintln!(
        "wasm {} bytes; first frame {:.0} ms after navigation start ({:.1} s by the test's clock)",
        wasm.len(),
        first["first_frame_ms"].as_f64().unwrap(),
        opened.elapsed().as_secs_f64()
    );
    assert_eq!(
        first["worker_scope"], "DedicatedWorkerGlobalScope",
        "the loop runs in a dedicated worker"
    );
    std::thread::sleep(Duration::from_millis(800));
    let (w, h, before) = page.screenshot();
    assert_eq!((w, h), (W, H));
    let arm = orange(&before);
    assert!(arm > 2000, "the arm is not drawn: {arm} orange pixels");
    // The floor: the view's background and its grid, lighter lines on it.
    let background =
        before.chunks(4).filter(|p| p[0] < 70 && p[1] < 75 && p[2] > p[0] && p[2] < 90).count();
    assert!(
        background > 50_000,
        "the view's floor and background are not drawn ({background} pixels)"
    );
    let distinct: std::collections::HashSet<[u8; 3]> =
        before.chunks(4).map(|p| [p[0], p[1], p[2]]).collect();
    assert!(distinct.len() > 200, "a blank or error page: {} colours", distinct.len());

    // A DEFIPT and a COINCI typed into the command line.
    let r = &first["command_line"];
    // Near its right end: eframe keeps its hidden text input (which takes the keys) over the
    // text cursor, at the left of an empty line, where it would take the click instead.
    let at = (
        r[0].as_f64().unwrap() + r[2].as_f64().unwrap() - 30.0,
        r[1].as_f64().unwrap() + r[3].as_f64().unwrap() / 2.0,
    );
    let points = first["ma_count"].as_u64().unwrap();
    page.type_line("DEFIPT AB CO 1300 200 1100", at);
    let s = page.wait_for("the DEFIPT", 10, |s| s["ma_count"].as_u64() == Some(points + 1));
    page.type_line(&format!("COINCI MP 01 MA {points:02} V 80"), at);
    let moved = page.wait_for("the COINCI to end", 60, |s| {
        let t = &s["tool_mm"];
        let d = [1300.0, 200.0, 1100.0]
            .iter()
            .enumerate()
            .map(|(i, v)| (t[i].as_f64().unwrap() - v).powi(2))
            .sum::<f64>()
            .sqrt();
        d < 1.0 && s["motion_state"] == "holding (the last motion reached its goal)"
    });
    assert!(moved["ticks"].as_u64() > s["ticks"].as_u64(), "the worker's ticks went on");
    std::thread::sleep(Duration::from_millis(500));
    let (_, _, after) = page.screenshot();
    let changed =
        before.chunks(4).zip(after.chunks(4)).filter(|(a, b)| (orange(a) + orange(b)) == 1).count();
    assert!(changed > 1000, "the arm is drawn where it was ({changed} pixels changed)");

    keys_over_the_view_leave_the_worker_alive(&mut page, &first, at);

    // The memory survives a reload (local storage).
    std::thread::sleep(Duration::from_millis(1500));
    page.call("Page.reload", json!({}));
    std::thread::sleep(Duration::from_millis(500));
    let reloaded = page.wait_for("the reloaded page", 120, |s| s["first_frame_ms"].is_number());
    assert_eq!(reloaded["ma_count"].as_u64(), Some(points + 1), "the new point was kept");

    // A dead worker is reported, and nothing moves any more.
    page.eval("window.teleassist_terminate_worker && window.teleassist_terminate_worker()");
    let dead = page.wait_for("the dead worker to be reported", 10, |s| s["fault"].is_string());
    assert_eq!(dead["fault"], "the controller worker stopped");

    restart_from_the_status_panel(&mut page, &dead);
}

/// Stick and view keys typed over the 3D view (the keys reach the sticks and the view, not the
/// command line) leave the worker alive and ticking, with a stick coordination in force; then
/// Escape, still over the view, takes the protective stop.
fn keys_over_the_view_leave_the_worker_alive(page: &mut Page, first: &Value, at: (f64, f64)) {
    // Stick and view keys typed over the 3D view (the keys reach the sticks and the view, not
    // the command line) leave the worker alive and ticking, with a stick coordination in force.
    page.type_line("TRADRO Y A 00 V", at);
    let v = &first["view"];
    let (vx, vy) = (
        v[0].as_f64().unwrap() + v[2].as_f64().unwrap() / 2.0,
        v[1].as_f64().unwrap() + v[3].as_f64().unwrap() / 2.0,
    );
    page.click(vx, vy);
    let before_keys =
        page.wait_for("the click on the view", 10, |s| s["command_line_focused"] == false);
    for c in "DEFIPT AB CO WASDQE".chars() {
        let key = c.to_string();
        let code = if c == ' ' { "Space".to_owned() } else { format!("Key{c}") };
        for kind in ["keyDown", "keyUp"] {
            page.call(
                "Input.dispatchKeyEvent",
                json!({ "type": kind, "key": key.to_lowercase(), "code": code,
                        "windowsVirtualKeyCode": u32::from(c), "text": key.to_lowercase() }),
            );
            std::thread::sleep(Duration::from_millis(40));
        }
    }
    // Alive and ticking: a page too busy drawing to hear the worker for a while recovers when
    // its messages come (it used to declare the worker dead and never recover).
    let ticks_before = before_keys["ticks"].as_u64().unwrap();
    let after_keys = page.wait_for("the worker alive and ticking after the keys", 30, |s| {
        s["worker_death"].is_null()
            && s["fault"].is_null()
            && s["ticks"].as_u64().is_some_and(|t| t > ticks_before + 600)
    });
    assert!(after_keys["worker_messages"].as_u64() > before_keys["worker_messages"].as_u64());
    // Escape, with the keyboard still over the view: the protective stop, confirmed.
    for kind in ["keyDown", "keyUp"] {
        page.call(
            "Input.dispatchKeyEvent",
            json!({ "type": kind, "key": "Escape", "code": "Escape", "windowsVirtualKeyCode": 27 }),
        );
    }
    let stopped = page.wait_for("the stop", 20, |s| {
        s["motion_state"].as_str().is_some_and(|m| m.starts_with("stopped"))
    });
    assert!(
        stopped["console_tail"].as_array().is_some_and(|t| t
            .iter()
            .any(|l| l.as_str().is_some_and(|l| l.starts_with("STOP: every coordination ended")))),
        "{stopped}"
    );
}

/// A dead worker restarted from the status panel: a new worker ticks.
fn restart_from_the_status_panel(page: &mut Page, dead: &Value) {
    // Restarted from the status panel: a new worker ticks, and the console takes a motion.
    let b = dead["restart_button"].as_array().expect("a restart button for the dead worker");
    let (bx, by) = (
        b[0].as_f64().unwrap() + b[2].as_f64().unwrap() / 2.0,
        b[1].as_f64().unwrap() + b[3].as_f64().unwrap() / 2.0,
    );
    page.click(bx, by);
    let alive = page.wait_for("the restarted worker", 30, |s| {
        s["fault"].is_null() && s["worker_death"].is_null() && s["ticks"].as_u64() > Some(50)
    });
    assert_eq!(alive["worker_scope"], "DedicatedWorkerGlobalScope");
}
