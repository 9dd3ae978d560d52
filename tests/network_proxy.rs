//! A TCP proxy the network tests control, between a console and the node on 127.0.0.1: it
//! passes bytes, delays them by a fixed time, stalls them (holds every byte, the connections
//! open, until told to pass again: nothing is lost, as with a link that hangs), or drops the
//! connections (closes them and refuses new ones until told to pass).

use std::io::{Read, Write};
use std::net::{Shutdown, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// What the proxy does to the bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fault {
    /// Passes them at once.
    Pass,
    /// Passes them this long after they came.
    Delay(Duration),
    /// Holds them until the next `Pass` or `Delay`.
    Stall,
    /// Closes the connections and refuses new ones.
    Drop,
}

/// The proxy: listens on `port`, forwards to `upstream`.
pub struct Proxy {
    /// Where consoles connect.
    pub port: u16,
    fault: Arc<Mutex<Fault>>,
    streams: Arc<Mutex<Vec<TcpStream>>>,
    running: Arc<AtomicBool>,
}

impl Proxy {
    /// A proxy to `upstream` (host:port), passing.
    ///
    /// # Panics
    /// When it cannot listen.
    #[must_use]
    pub fn start(upstream: String) -> Self {
        let listener = TcpListener::bind("127.0.0.1:0").expect("a port");
        let port = listener.local_addr().expect("its address").port();
        let fault = Arc::new(Mutex::new(Fault::Pass));
        let streams: Arc<Mutex<Vec<TcpStream>>> = Arc::default();
        let running = Arc::new(AtomicBool::new(true));
        let (f, s, r) = (Arc::clone(&fault), Arc::clone(&streams), Arc::clone(&running));
        std::thread::spawn(move || {
            for client in listener.incoming() {
                if !r.load(Ordering::Relaxed) {
                    break;
                }
                let Ok(client) = client else { continue };
                if *f.lock().expect("fault") == Fault::Drop {
                    let _ = client.shutdown(Shutdown::Both);
                    continue;
                }
                let Ok(server) = TcpStream::connect(&upstream) else { continue };
                let _ = client.set_nodelay(true);
                let _ = server.set_nodelay(true);
                for stream in [&client, &server] {
                    if let Ok(c) = stream.try_clone() {
                        s.lock().expect("streams").push(c);
                    }
                }
                pump(&client, &server, &f);
                pump(&server, &client, &f);
            }
        });
        Self { port, fault, streams, running }
    }

    /// From now on, `fault`.
    ///
    /// # Panics
    /// When a lock is poisoned.
    pub fn set(&self, fault: Fault) {
        *self.fault.lock().expect("fault") = fault;
        if fault == Fault::Drop {
            for s in self.streams.lock().expect("streams").drain(..) {
                let _ = s.shutdown(Shutdown::Both);
            }
        }
    }
}

impl Drop for Proxy {
    fn drop(&mut self) {
        self.running.store(false, Ordering::Relaxed);
        self.set(Fault::Drop);
        let _ = TcpStream::connect(("127.0.0.1", self.port));
    }
}

/// Copies `from` to `to` through the fault: a reader stamps each chunk, a writer sends it when
/// the fault lets it.
fn pump(from: &TcpStream, to: &TcpStream, fault: &Arc<Mutex<Fault>>) {
    let (Ok(mut from), Ok(mut to)) = (from.try_clone(), to.try_clone()) else { return };
    let (tx, rx) = mpsc::channel::<(Instant, Vec<u8>)>();
    std::thread::spawn(move || {
        let mut buf = vec![0u8; 64 * 1024];
        while let Ok(n) = from.read(&mut buf) {
            if n == 0 || tx.send((Instant::now(), buf[..n].to_vec())).is_err() {
                break;
            }
        }
    });
    let fault = Arc::clone(fault);
    std::thread::spawn(move || {
        while let Ok((came, bytes)) = rx.recv() {
            loop {
                let now = *fault.lock().expect("fault");
                match now {
                    Fault::Pass => break,
                    Fault::Delay(d) if came.elapsed() >= d => break,
                    Fault::Delay(d) => std::thread::sleep(d.saturating_sub(came.elapsed())),
                    Fault::Stall => std::thread::sleep(Duration::from_millis(2)),
                    Fault::Drop => return,
                }
            }
            if to.write_all(&bytes).is_err() {
                break;
            }
        }
        let _ = to.shutdown(Shutdown::Both);
    });
}
