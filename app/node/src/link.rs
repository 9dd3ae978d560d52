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
    let mut config = match config {
        Some(path) => Config::from_file(path)
            .map_err(|e| LinkError::Config { path: path.display().to_string(), why: words(&e) })?,
        None => Config::default(),
    };
    let set = |config: &mut Config, key: &str, value: &str| {
        config.insert_json5(key, value).map_err(|e| LinkError::Open(format!("{key}: {e}")))
    };
    set(&mut config, "scouting/multicast/enabled", "false")?;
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
