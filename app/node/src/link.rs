//! Opening the Zenoh session of a node or a console. The configuration is Zenoh's own (a
//! `--zenoh CONFIG.json5` file: TLS, user and password, access control; README, "Two
//! machines"), with what teleassist decides on top: the node is a peer that listens on the
//! endpoints it is given, a console is a client that connects to the node's endpoint and
//! listens on nothing, and multicast scouting is off for both, whatever the file says, so that
//! they find each other only through the endpoints given. A console whose node goes away keeps
//! trying to reconnect, every quarter of a second at first.

use std::path::Path;

use zenoh::{Config, Session, Wait as _};

/// Why a session could not be opened.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// The Zenoh configuration file could not be read.
    #[error("the Zenoh configuration {path}: {why}")]
    Config {
        /// The file.
        path: String,
        /// What Zenoh said.
        why: String,
    },
    /// An endpoint is not a Zenoh locator.
    #[error("{endpoint:?} is not an endpoint like tcp/127.0.0.1:7447 or tls/host:7447: {why}")]
    Endpoint {
        /// As given.
        endpoint: String,
        /// What Zenoh said.
        why: String,
    },
    /// Zenoh could not open the session (nothing listens there, the credentials were refused,
    /// the port is taken).
    #[error("{0}")]
    Open(String),
    /// A node would listen beyond this machine with neither authentication nor access control.
    #[error(
        "the node would listen on {endpoints} without authentication and access control: anyone \
         who reaches it could take control and move the arm. Make the cell's keys \
         (teleassist cell-keys DIR --node HOST --users …) and serve with --zenoh DIR/node.json5, \
         listen on 127.0.0.1 only, or give --insecure to take the risk knowingly"
    )]
    Exposed {
        /// Where it would listen.
        endpoints: String,
    },
}

/// Which side of the link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The controller node: a peer, listening.
    Node,
    /// A console: a client of the node.
    Console,
}

/// Opens a session in `role`, from the Zenoh configuration `config` if given, on `endpoints`
/// (the node listens on them, a console connects to them).
///
/// # Errors
/// [`LinkError`] when the file, an endpoint or the session fails.
pub fn open(role: Role, config: Option<&Path>, endpoints: &[String]) -> Result<Session, LinkError> {
    let config = session_config(role, config, endpoints)?;
    open_with(role, config, endpoints)
}

/// Opens a session in `role` with a configuration [`session_config`] made.
///
/// # Errors
/// [`LinkError::Open`] when the session fails.
pub fn open_with(role: Role, config: Config, endpoints: &[String]) -> Result<Session, LinkError> {
    zenoh::open(config).wait().map_err(|e| {
        let what = match role {
            Role::Node => "the node could not open its session",
            Role::Console => "could not reach the node",
        };
        LinkError::Open(format!("{what} on {}: {}", endpoints.join(", "), words(&e)))
    })
}

/// Zenoh's error for people: without the place in Zenoh's source it ends with.
fn words(e: &impl std::fmt::Display) -> String {
    let text = e.to_string();
    if text.starts_with("Unable to connect to any of") {
        return "nothing answered (no node listens there, or it refused this link or its credentials)"
            .to_owned();
    }
    let text = text.split(" at /").next().unwrap_or_default();
    text.trim_end_matches(['.', ' ']).to_owned()
}

/// The configuration [`open`] opens with.
///
/// # Errors
/// [`LinkError`] when the file or an endpoint fails.
pub fn session_config(
    role: Role,
    config: Option<&Path>,
    endpoints: &[String],
) -> Result<Config, LinkError> {
    let config_path = config;
    let mut config = match config {
        Some(path) => Config::from_file(path)
            .map_err(|e| LinkError::Config { path: path.display().to_string(), why: words(&e) })?,
        None => Config::default(),
    };
    let set = |config: &mut Config, key: &str, value: &str| {
        config.insert_json5(key, value).map_err(|e| LinkError::Open(format!("{key}: {e}")))
    };
    if let Some(folder) = config_path.and_then(Path::parent) {
        resolve_paths(&mut config, folder)?;
    }
    set(&mut config, "scouting/multicast/enabled", "false")?;
    // Never Zenoh's 1 GiB default: a message is at most what the other side may send.
    let largest = match role {
        Role::Node => NODE_MAX_MESSAGE_BYTES,
        Role::Console => CONSOLE_MAX_MESSAGE_BYTES,
    };
    set(&mut config, "transport/link/rx/max_message_size", &largest.to_string())?;
    let list = serde_json::to_string(endpoints).unwrap_or_else(|_| "[]".to_owned());
    for endpoint in endpoints {
        // Zenoh's parse, one endpoint at a time, so that the error names it.
        if let Err(e) = endpoint.parse::<zenoh::config::EndPoint>() {
            return Err(LinkError::Endpoint { endpoint: endpoint.clone(), why: e.to_string() });
        }
    }
    match role {
        Role::Node => {
            set(&mut config, "mode", "\"peer\"")?;
            if !endpoints.is_empty() {
                set(&mut config, "listen/endpoints", &list)?;
            }
            // Zenoh's own default would listen on every interface, on a port of its choosing:
            // a node listens only where it is told.
            let listen = config.get_json("listen/endpoints").unwrap_or_default();
            if listen.contains("[::]:0") || !listen.contains('/') {
                return Err(LinkError::Open(
                    "no endpoint to listen on: give --listen, or listen.endpoints in the Zenoh configuration".to_owned(),
                ));
            }
            // Peers that gossip would tell each console where the others are: they need not know.
            set(&mut config, "scouting/gossip/enabled", "false")?;
        }
        Role::Console => {
            set(&mut config, "mode", "\"client\"")?;
            set(&mut config, "connect/endpoints", &list)?;
            set(&mut config, "listen/endpoints", "[]")?;
            set(
                &mut config,
                "connect/retry",
                "{ period_init_ms: 250, period_max_ms: 1000, period_increase_factor: 2 }",
            )?;
        }
    }
    Ok(config)
}

/// The largest message a node takes, bytes: the holder's largest (a memory of space).
pub const NODE_MAX_MESSAGE_BYTES: usize = crate::node::HOLDER_MAX_BYTES + 64 * 1024;
/// The largest message a console takes, bytes: the node's memory message.
pub const CONSOLE_MAX_MESSAGE_BYTES: usize = crate::node::HOLDER_MAX_BYTES + 64 * 1024;

/// The configuration's keys that name files.
const PATH_KEYS: [&str; 6] = [
    "transport/link/tls/root_ca_certificate",
    "transport/link/tls/listen_certificate",
    "transport/link/tls/listen_private_key",
    "transport/link/tls/connect_certificate",
    "transport/link/tls/connect_private_key",
    "transport/auth/usrpwd/dictionary_file",
];

/// The files a configuration names, relative to its own folder when they are relative (so
/// that a cell's configuration works from wherever it is run).
fn resolve_paths(config: &mut Config, folder: &Path) -> Result<(), LinkError> {
    for key in PATH_KEYS {
        let Ok(json) = config.get_json(key) else { continue };
        let Ok(serde_json::Value::String(path)) = serde_json::from_str::<serde_json::Value>(&json)
        else {
            continue;
        };
        if Path::new(&path).is_relative() {
            let full = folder.join(&path);
            let value = serde_json::to_string(&full.display().to_string()).unwrap_or_default();
            config.insert_json5(key, &value).map_err(|e| LinkError::Open(format!("{key}: {e}")))?;
        }
    }
    Ok(())
}

/// How open a node's configuration leaves it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Exposure {
    endpoints: Vec<String>,
    /// The links beyond this machine (listened on or dialled).
    open: Vec<String>,
    insecure: bool,
}

impl Exposure {
    /// Where it listens.
    #[must_use]
    pub fn endpoints(&self) -> &[String] {
        &self.endpoints
    }

    /// Whether it listens beyond this machine without authentication and access control (it
    /// was told `--insecure`).
    #[must_use]
    pub fn insecure(&self) -> bool {
        self.insecure
    }

    /// What the node says on its log about it, if anything.
    #[must_use]
    pub fn warning(&self) -> Option<String> {
        self.insecure.then(|| {
            format!(
                "INSECURE: open on {} without authentication and access control (--insecure): \
                 anyone who reaches it can take control and move the arm",
                self.open.join(", ")
            )
        })
    }
}

/// Whether an endpoint's address is this machine alone (a Unix socket is).
fn is_loopback(endpoint: &str) -> bool {
    if endpoint.starts_with("unixsock-stream/") {
        return true;
    }
    let address = endpoint.split_once('/').map_or(endpoint, |(_, a)| a);
    let address = address.split(['#', '?']).next().unwrap_or_default();
    let host = match address.rsplit_once(':') {
        Some((host, _port)) => host,
        None => address,
    };
    let host = host.trim_start_matches('[').trim_end_matches(']');
    host == "localhost" || host.parse::<std::net::IpAddr>().is_ok_and(|ip| ip.is_loopback())
}

/// How open the node's session `config` is: a node listens beyond this machine only with
/// authentication (user and password, or client certificates) and access control that denies
/// by default, or when told `insecure`.
///
/// # Errors
/// [`LinkError::Exposed`] for a node that would listen beyond this machine, unauthenticated,
/// without `insecure`.
pub fn exposure(config: &Config, insecure: bool) -> Result<Exposure, LinkError> {
    let get = |key: &str| {
        config
            .get_json(key)
            .ok()
            .and_then(|j| serde_json::from_str::<serde_json::Value>(&j).ok())
            .unwrap_or(serde_json::Value::Null)
    };
    let list = |key: &str| -> Vec<String> {
        match get(key) {
            serde_json::Value::Array(list) => {
                list.iter().filter_map(|v| v.as_str().map(str::to_owned)).collect()
            }
            // Zenoh's per-mode form: { router: [...], peer: [...] }.
            serde_json::Value::Object(modes) => modes
                .get("peer")
                .and_then(|v| v.as_array())
                .map(|l| l.iter().filter_map(|v| v.as_str().map(str::to_owned)).collect())
                .unwrap_or_default(),
            _ => Vec::new(),
        }
    };
    let endpoints = list("listen/endpoints");
    // A node that dials out joins whatever is there: those links count as much as its own.
    let links: Vec<String> = endpoints.iter().cloned().chain(list("connect/endpoints")).collect();
    let open: Vec<&String> = links.iter().filter(|e| !is_loopback(e)).collect();
    let passwords = get("transport/auth/usrpwd/dictionary_file").is_string();
    let certificates = get("transport/link/tls/enable_mtls").as_bool() == Some(true);
    let access = get("access_control/enabled").as_bool() == Some(true)
        && get("access_control/default_permission").as_str() == Some("deny");
    // Beyond this machine every link is TLS (a password over plain TCP is anyone's to read), a
    // console proves who it is, and access control denies by default.
    let secured =
        open.iter().all(|e| e.starts_with("tls/")) && (passwords || certificates) && access;
    if !open.is_empty() && !secured && !insecure {
        let named = open.iter().map(|e| e.as_str()).collect::<Vec<_>>().join(", ");
        return Err(LinkError::Exposed { endpoints: named });
    }
    let insecure = !open.is_empty() && !secured;
    let open = open.into_iter().cloned().collect();
    Ok(Exposure { endpoints, open, insecure })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_endpoint_is_named() {
        let e = session_config(Role::Console, None, &["tcp-127.0.0.1".to_owned()]).unwrap_err();
        assert!(e.to_string().contains("tcp-127.0.0.1"), "{e}");
        let e = session_config(Role::Node, Some(Path::new("/nonexistent.json5")), &[]).unwrap_err();
        assert!(e.to_string().contains("/nonexistent.json5"), "{e}");
    }

    #[test]
    fn a_node_told_no_endpoint_does_not_listen_on_zenohs_default() {
        let e = session_config(Role::Node, None, &[]).unwrap_err();
        assert!(e.to_string().contains("no endpoint to listen on"), "{e}");
        assert!(session_config(Role::Node, None, &["tcp/127.0.0.1:7447".to_owned()]).is_ok());
    }

    #[test]
    fn a_node_beyond_loopback_needs_authentication_and_access_control_or_insecure() {
        let node =
            |endpoint: &str| session_config(Role::Node, None, &[endpoint.to_owned()]).unwrap();
        for local in ["tcp/127.0.0.1:7447", "tcp/localhost:7447", "tcp/[::1]:7447"] {
            assert!(!exposure(&node(local), false).unwrap().insecure(), "{local}");
        }
        let open = node("tcp/0.0.0.0:7447");
        let e = exposure(&open, false).unwrap_err();
        assert!(e.to_string().contains("cell-keys"), "{e}");
        let insecure = exposure(&open, true).unwrap();
        assert!(insecure.insecure() && insecure.warning().unwrap().contains("INSECURE"));
        // Passwords and a deny-by-default access control make it secure.
        let mut secured = node("tls/0.0.0.0:7447");
        secured
            .insert_json5("transport/auth/usrpwd/dictionary_file", "\"/x/passwords.txt\"")
            .unwrap();
        secured.insert_json5("access_control/enabled", "true").unwrap();
        secured.insert_json5("access_control/default_permission", "\"deny\"").unwrap();
        assert!(!exposure(&secured, false).unwrap().insecure());
        // Passwords over plain TCP are not: anyone on the path reads them.
        let mut plain = node("tcp/0.0.0.0:7447");
        plain
            .insert_json5("transport/auth/usrpwd/dictionary_file", "\"/x/passwords.txt\"")
            .unwrap();
        plain.insert_json5("access_control/enabled", "true").unwrap();
        plain.insert_json5("access_control/default_permission", "\"deny\"").unwrap();
        assert!(exposure(&plain, false).is_err());
        // Nor is dialling out to a router elsewhere from a node that listens on 127.0.0.1.
        let mut dials = node("tcp/127.0.0.1:7447");
        dials.insert_json5("connect/endpoints", "[\"tcp/192.0.2.1:7447\"]").unwrap();
        let e = exposure(&dials, false).unwrap_err();
        assert!(e.to_string().contains("192.0.2.1"), "{e}");
        // Access control alone is not enough.
        let mut half = node("tcp/0.0.0.0:7447");
        half.insert_json5("access_control/enabled", "true").unwrap();
        half.insert_json5("access_control/default_permission", "\"deny\"").unwrap();
        assert!(exposure(&half, false).is_err());
        // And Zenoh's default maximum message of 1 GiB is never left.
        let size = open.get_json("transport/link/rx/max_message_size").unwrap();
        assert_eq!(size, NODE_MAX_MESSAGE_BYTES.to_string());
    }

    #[test]
    fn a_configurations_files_are_found_beside_it() {
        let dir =
            std::env::temp_dir().join(format!("teleassist-link-paths-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("node.json5");
        std::fs::write(
            &file,
            "{ listen: { endpoints: [\"tcp/127.0.0.1:0\"] }, transport: { auth: { usrpwd: { dictionary_file: \"passwords.txt\" } } } }",
        )
        .unwrap();
        let config = session_config(Role::Node, Some(&file), &[]).unwrap();
        let path = config.get_json("transport/auth/usrpwd/dictionary_file").unwrap();
        assert!(path.contains(&dir.join("passwords.txt").display().to_string()), "{path}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn multicast_scouting_is_off_whatever_the_file_says() {
        let dir = std::env::temp_dir().join(format!("teleassist-link-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("zenoh.json5");
        std::fs::write(
            &file,
            "{ scouting: { multicast: { enabled: true } }, listen: { endpoints: [\"tcp/127.0.0.1:0\"] } }",
        )
        .unwrap();
        let config = session_config(Role::Node, Some(&file), &[]).unwrap();
        assert_eq!(config.get_json("scouting/multicast/enabled").unwrap(), "false");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
