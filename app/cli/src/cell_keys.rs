//! `teleassist cell-keys DIR --node HOST --users alice,bob --operators alice [--cell NAME]
//! [--port N]`: a cell's security in one command. It makes an authority for the cell, the
//! node's certificate (for the host or address the consoles connect to) and one certificate
//! per user (its common name the user's name), a random password per user, and both Zenoh
//! configurations: the node's (`DIR/node.json5`: TLS with client certificates, user and
//! password, access control that denies by default, lets every user watch and STOP, and lets
//! the operators alone put requests, each on its own keys) and one per user
//! (`DIR/USER/console.json5`, with that user's certificate, key and password beside it: the
//! folder to hand to that user). The authority's key goes apart (`DIR/authority/`), to keep off
//! the node. Keys, passwords and configurations are written readable by their owner alone, in a
//! folder the command makes itself: an existing one is never written into.

use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use rcgen::{
    BasicConstraints, CertificateParams, DistinguishedName, DnType, ExtendedKeyUsagePurpose, IsCa,
    Issuer, KeyPair, KeyUsagePurpose,
};
use teleassist_node::keys::{CellKeys, Channel, user_name};
use teleassist_node::link::NODE_MAX_MESSAGE_BYTES;

use super::UsageError;

/// How long the certificates are valid, days (as a public authority's, at most).
const VALID_DAYS: i64 = 825;

#[derive(Debug, Args)]
pub(super) struct CellKeysArgs {
    /// The folder to make (it must not exist).
    dir: PathBuf,
    /// The node's host name or address, as the consoles will connect to it.
    #[arg(long, value_name = "HOST")]
    node: String,
    /// Every user of the cell, comma-separated: each gets a certificate and a password.
    #[arg(long, value_name = "NAMES", value_delimiter = ',', required = true)]
    users: Vec<String>,
    /// The users who may take control, comma-separated (among --users); the others observe
    /// and may STOP.
    #[arg(long, value_name = "NAMES", value_delimiter = ',', required = true)]
    operators: Vec<String>,
    /// The cell's name, as the node serves it.
    #[arg(long, value_name = "NAME", default_value = "rv80")]
    cell: String,
    /// The port the node listens on.
    #[arg(long, value_name = "N", default_value_t = 7447)]
    port: u16,
}

/// A file readable by its owner alone (the folder's umask aside).
fn write_private(path: &Path, text: &str) -> anyhow::Result<()> {
    let mut options = std::fs::OpenOptions::new();
    options.write(true).create_new(true);
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o600);
    let mut file =
        options.open(path).with_context(|| format!("cannot write {}", path.display()))?;
    file.write_all(text.as_bytes()).with_context(|| format!("cannot write {}", path.display()))
}

/// A folder its owner alone may enter.
fn make_private_dir(path: &Path) -> anyhow::Result<()> {
    let mut builder = std::fs::DirBuilder::new();
    #[cfg(unix)]
    std::os::unix::fs::DirBuilderExt::mode(&mut builder, 0o700);
    builder.create(path).with_context(|| format!("cannot make {}", path.display()))
}

/// The civil date of `days` since 1970-01-01 (Howard Hinnant's algorithm).
fn civil_from_days(days: i64) -> (i32, u8, u8) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    // In range for any date of this era.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    (year as i32, month as u8, day as u8)
}

/// Certificate parameters valid from yesterday for [`VALID_DAYS`].
fn params(alt_names: Vec<String>, common_name: &str) -> anyhow::Result<CertificateParams> {
    let mut p =
        CertificateParams::new(alt_names).context("a name that cannot be in a certificate")?;
    let today = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| i64::try_from(d.as_secs() / 86_400).unwrap_or(0));
    let (y, m, d) = civil_from_days(today - 1);
    p.not_before = rcgen::date_time_ymd(y, m, d);
    let (y, m, d) = civil_from_days(today + VALID_DAYS);
    p.not_after = rcgen::date_time_ymd(y, m, d);
    let mut name = DistinguishedName::new();
    name.push(DnType::CommonName, common_name);
    p.distinguished_name = name;
    Ok(p)
}

/// A random password: 24 hexadecimal digits (96 bits) from the system's generator.
fn password() -> anyhow::Result<String> {
    let mut bytes = [0u8; 12];
    getrandom::fill(&mut bytes)
        .map_err(|e| anyhow::anyhow!("no randomness for a password: {e}"))?;
    Ok(bytes.iter().fold(String::new(), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    }))
}

/// The access control and the rest of the node's configuration.
fn node_config(
    args: &CellKeysArgs,
    keys: &CellKeys,
    users: &[String],
    operators: &[String],
) -> String {
    let cell = keys.cell();
    let quoted =
        |list: &[String]| list.iter().map(|u| format!("\"{u}\"")).collect::<Vec<_>>().join(", ");
    let node = format!("teleassist/{cell}/node");
    let mut rules = format!(
        r#"      {{ id: "watch-in", messages: ["declare_subscriber", "query"], flows: ["ingress"], permission: "allow", key_exprs: ["{node}/state", "{node}/memory", "{node}/cell", "{node}/lines", "{node}/ping"] }},
      {{ id: "watch-out", messages: ["put", "reply", "declare_subscriber", "declare_queryable"], flows: ["egress"], permission: "allow", key_exprs: ["teleassist/{cell}/**"] }},
"#
    );
    let mut policies = format!(
        "      {{ rules: [\"watch-in\", \"watch-out\"], subjects: [{}] }},\n",
        quoted(users)
    );
    let mut subjects = String::new();
    for user in users {
        let stop = keys.user_sessions(user, Channel::Stop);
        let _ = writeln!(
            rules,
            r#"      {{ id: "stop-{user}", messages: ["put"], flows: ["ingress"], permission: "allow", key_exprs: ["{stop}"] }},"#
        );
        let _ = writeln!(
            rules,
            r#"      {{ id: "replies-{user}", messages: ["declare_subscriber"], flows: ["ingress"], permission: "allow", key_exprs: ["{node}/reply/{user}/**"] }},"#
        );
        let mut own = format!("\"stop-{user}\", \"replies-{user}\"");
        if operators.contains(user) {
            let request = keys.user_sessions(user, Channel::Request);
            let _ = writeln!(
                rules,
                r#"      {{ id: "request-{user}", messages: ["put"], flows: ["ingress"], permission: "allow", key_exprs: ["{request}"] }},"#
            );
            let _ = write!(own, ", \"request-{user}\"");
        }
        let _ = writeln!(policies, "      {{ rules: [{own}], subjects: [\"{user}\"] }},");
        let _ = writeln!(
            subjects,
            "      {{ id: \"{user}\", cert_common_names: [\"{user}\"], usernames: [\"{user}\"] }},"
        );
    }
    format!(
        r#"// The controller node's Zenoh configuration for cell "{cell}", made by `teleassist cell-keys`.
// Serve with:  teleassist serve --zenoh {dir}/node.json5 --cell {cell} --operators {ops}
// Every link is TLS; a console shows a certificate of this cell's authority and its user's
// password; access control lets every user watch the cell and STOP it, and the operators alone
// put requests, each on its own keys (the node reads who is asking from the key). File names are
// relative to this file's folder.
{{
  listen: {{ endpoints: ["tls/0.0.0.0:{port}"] }},
  transport: {{
    link: {{
      tls: {{
        root_ca_certificate: "ca.pem",
        listen_certificate: "node.pem",
        listen_private_key: "node-key.pem",
        enable_mtls: true,
      }},
      rx: {{ max_message_size: {max} }},
    }},
    auth: {{
      usrpwd: {{ dictionary_file: "passwords.txt" }},
    }},
  }},
  access_control: {{
    enabled: true,
    default_permission: "deny",
    rules: [
{rules}    ],
    subjects: [
{subjects}    ],
    policies: [
{policies}    ],
  }},
}}
"#,
        dir = args.dir.display(),
        ops = operators.join(","),
        port = args.port,
        max = NODE_MAX_MESSAGE_BYTES,
    )
}

/// One user's console configuration.
fn console_config(args: &CellKeysArgs, user: &str, password: &str) -> String {
    format!(
        r#"// {user}'s console configuration for cell "{cell}", made by `teleassist cell-keys`: the cell's
// authority, {user}'s certificate and key, and {user}'s password (keep this folder to yourself).
// Connect with:  teleassist --connect tls/{node}:{port} --cell {cell} --user {user} --zenoh console.json5
// File names are relative to this file's folder.
{{
  transport: {{
    link: {{
      tls: {{
        root_ca_certificate: "ca.pem",
        connect_certificate: "{user}.pem",
        connect_private_key: "{user}-key.pem",
        enable_mtls: true,
      }},
    }},
    auth: {{
      usrpwd: {{ user: "{user}", password: "{password}" }},
    }},
  }},
}}
"#,
        cell = args.cell,
        node = args.node,
        port = args.port,
    )
}

pub(super) fn run(args: &CellKeysArgs, out: &mut dyn Write) -> anyhow::Result<u8> {
    let keys = CellKeys::new(&args.cell).map_err(|e| UsageError(format!("--cell: {e}")))?;
    let names = |list: &[String], flag: &str| -> anyhow::Result<Vec<String>> {
        let mut names = Vec::new();
        for n in list {
            let n = user_name(n.trim()).map_err(|e| UsageError(format!("{flag}: {e}")))?;
            if !names.contains(&n) {
                names.push(n);
            }
        }
        Ok(names)
    };
    let users = names(&args.users, "--users")?;
    let operators = names(&args.operators, "--operators")?;
    if let Some(stranger) = operators.iter().find(|o| !users.contains(o)) {
        return Err(UsageError(format!("--operators: {stranger} is not among --users")).into());
    }
    if args.node.trim().is_empty() {
        return Err(UsageError("--node: the host or address consoles connect to".to_owned()).into());
    }
    if args.dir.exists() {
        return Err(UsageError(format!(
            "{} exists: a cell's keys are made in a folder of their own, never over another",
            args.dir.display()
        ))
        .into());
    }
    make_private_dir(&args.dir)?;
    let dir = &args.dir;
    make_private_dir(&dir.join("authority"))?;

    // The authority.
    let ca_key = KeyPair::generate().context("the authority's key")?;
    let mut ca = params(Vec::new(), &format!("teleassist cell {} authority", args.cell))?;
    ca.is_ca = IsCa::Ca(BasicConstraints::Unconstrained);
    ca.key_usages = vec![KeyUsagePurpose::KeyCertSign, KeyUsagePurpose::CrlSign];
    let ca_cert = ca.self_signed(&ca_key).context("the authority's certificate")?;
    let issuer = Issuer::new(ca, &ca_key);
    write_private(&dir.join("ca.pem"), &ca_cert.pem())?;
    write_private(&dir.join("authority/ca-key.pem"), &ca_key.serialize_pem())?;

    // The node: a server (and a client, as Zenoh peers are both).
    let node_key = KeyPair::generate().context("the node's key")?;
    let mut node = params(vec![args.node.trim().to_owned()], "node")?;
    node.key_usages = vec![KeyUsagePurpose::DigitalSignature];
    node.extended_key_usages =
        vec![ExtendedKeyUsagePurpose::ServerAuth, ExtendedKeyUsagePurpose::ClientAuth];
    let node_cert = node.signed_by(&node_key, &issuer).context("the node's certificate")?;
    write_private(&dir.join("node.pem"), &node_cert.pem())?;
    write_private(&dir.join("node-key.pem"), &node_key.serialize_pem())?;

    // Each user: a certificate, a password, a folder to hand over.
    let mut dictionary = String::new();
    for user in &users {
        let key = KeyPair::generate().context("a user's key")?;
        let mut p = params(Vec::new(), user)?;
        p.key_usages = vec![KeyUsagePurpose::DigitalSignature];
        p.extended_key_usages = vec![ExtendedKeyUsagePurpose::ClientAuth];
        let cert = p.signed_by(&key, &issuer).with_context(|| format!("{user}'s certificate"))?;
        let secret = password()?;
        let _ = writeln!(dictionary, "{user}:{secret}");
        let folder = dir.join(user);
        make_private_dir(&folder)?;
        write_private(&folder.join("ca.pem"), &ca_cert.pem())?;
        write_private(&folder.join(format!("{user}.pem")), &cert.pem())?;
        write_private(&folder.join(format!("{user}-key.pem")), &key.serialize_pem())?;
        write_private(&folder.join("console.json5"), &console_config(args, user, &secret))?;
    }
    write_private(&dir.join("passwords.txt"), &dictionary)?;
    write_private(&dir.join("node.json5"), &node_config(args, &keys, &users, &operators))?;
    writeln!(out, "made the keys of cell {} in {}", args.cell, dir.display())?;
    writeln!(
        out,
        "  keep {}/authority/ off the node and safe: its key makes certificates any node of the cell trusts",
        dir.display()
    )?;
    writeln!(
        out,
        "  on the node:  teleassist serve --zenoh {}/node.json5 --cell {} --operators {}",
        dir.display(),
        args.cell,
        operators.join(",")
    )?;
    for user in &users {
        let role = if operators.contains(user) { "operator" } else { "observer" };
        writeln!(
            out,
            "  {user} ({role}): hand over {}/{user}/, then  teleassist --connect tls/{}:{} --cell {} --user {user} --zenoh {user}/console.json5",
            dir.display(),
            args.node.trim(),
            args.port,
            args.cell
        )?;
    }
    Ok(0)
}

#[cfg(test)]
mod tests {
    use super::civil_from_days;

    #[test]
    fn days_since_the_epoch_are_civil_dates() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
        assert_eq!(civil_from_days(20_808), (2026, 12, 21));
    }
}
