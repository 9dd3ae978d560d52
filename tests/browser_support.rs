//! The browser test's side of Chromium: launching it headless with the DevTools protocol, a page
//! client over its websocket (calls, evaluations, the page's readout, screenshots, clicks and
//! typing as a hand does them), and the page's console log kept for failure messages.

use base64::Engine;
use serde_json::{Value, json};
use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use teleassist_tests::web_build;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

pub const W: u32 = 1280;
pub const H: u32 = 800;

/// Chromium, headless, with a fresh profile; killed when dropped.
pub struct Browser {
    child: Child,
    _profile: TempDir,
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

pub struct TempDir(std::path::PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A DevTools connection to one page (a flattened session).
pub struct Page {
    socket: WebSocket<MaybeTlsStream<TcpStream>>,
    session: String,
    next: u64,
}

pub fn launch() -> (Browser, WebSocket<MaybeTlsStream<TcpStream>>) {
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

pub fn page_log() -> String {
    LOG.lock().map(|l| l.join("\n")).unwrap_or_default()
}

pub fn call_on(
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
    pub fn open(mut socket: WebSocket<MaybeTlsStream<TcpStream>>) -> Self {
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

    pub fn call(&mut self, method: &str, params: Value) -> Value {
        self.next += 1;
        call_on(&mut self.socket, self.next, Some(&self.session.clone()), method, params)
    }

    pub fn eval(&mut self, expression: &str) -> Value {
        let r = self
            .call("Runtime.evaluate", json!({ "expression": expression, "returnByValue": true }));
        r["result"]["value"].clone()
    }

    /// The page's readout (`teleassist_status`), once the app runs.
    pub fn status(&mut self) -> Option<Value> {
        let v = self
            .eval("window.teleassist_status ? JSON.stringify(window.teleassist_status()) : null");
        v.as_str().map(|s| serde_json::from_str(s).unwrap())
    }

    pub fn wait_for(&mut self, what: &str, secs: u64, ok: impl Fn(&Value) -> bool) -> Value {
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

    pub fn screenshot(&mut self) -> (u32, u32, Vec<u8>) {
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
    pub fn click(&mut self, x: f64, y: f64) {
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
    pub fn type_line(&mut self, line: &str, at: (f64, f64)) {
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
