//! What every table says about where it comes from, in its Parquet key-value metadata, beside
//! the format and tool version of [`crate::outdir`]: the git commit, the command line and the
//! host; and the units map of its columns.

/// Key-value metadata key of the units map: a JSON object from column name to unit, for
/// readers that do not show Arrow field metadata (DuckDB's `parquet_kv_metadata`, polars).
pub const UNITS_KEY: &str = "trackdyn.units";

/// The git commit trackdyn was built from; `None` when built outside a git checkout.
pub fn commit() -> Option<&'static str> {
    Some(env!("TRACKDYN_GIT_COMMIT")).filter(|c| !c.is_empty())
}

/// The host name, from the kernel, `/etc/hostname` or the environment; `None` if none says.
pub fn host() -> Option<String> {
    let files = ["/proc/sys/kernel/hostname", "/etc/hostname"];
    let from_file = files.iter().find_map(|f| std::fs::read_to_string(f).ok());
    let env = || std::env::var("HOSTNAME").or_else(|_| std::env::var("COMPUTERNAME")).ok();
    from_file.or_else(env).map(|h| h.trim().to_string()).filter(|h| !h.is_empty())
}

/// The process's command line, each argument quoted for a POSIX shell where it needs it.
pub fn command_line() -> String {
    std::env::args_os().map(|a| shell_quote(&a.to_string_lossy())).collect::<Vec<_>>().join(" ")
}

fn shell_quote(s: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c);
    if !s.is_empty() && s.chars().all(plain) { s.to_string() } else { format!("'{}'", s.replace('\'', r"'\''")) }
}

/// The provenance entries: commit (when known), command line, host (when known).
pub fn entries() -> Vec<(String, String)> {
    let mut md = Vec::new();
    if let Some(c) = commit() {
        md.push(("trackdyn.commit".to_string(), c.to_string()));
    }
    md.push(("trackdyn.command_line".to_string(), command_line()));
    if let Some(h) = host() {
        md.push(("trackdyn.host".to_string(), h));
    }
    md
}

/// The units map of `columns` (name, unit) as the JSON text stored under [`UNITS_KEY`];
/// columns without a unit are left out.
pub fn units_json<'a>(columns: impl IntoIterator<Item = (&'a str, Option<&'a str>)>) -> String {
    let map: serde_json::Map<String, serde_json::Value> =
        columns.into_iter().filter_map(|(n, u)| Some((n.to_string(), u?.to_string().into()))).collect();
    serde_json::Value::Object(map).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_round_trips_in_a_shell() {
        assert_eq!(shell_quote("train.speed=37"), "train.speed=37");
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
        assert_eq!(shell_quote(""), "''");
    }

    #[test]
    fn entries_carry_the_command_line() {
        let e = entries();
        assert!(e.iter().any(|(k, v)| k == "trackdyn.command_line" && v.contains("trackdyn")), "{e:?}");
    }

    #[test]
    fn units_map_skips_columns_without_unit() {
        let j = units_json([("train.speed", Some("m/s")), ("run_id", None)]);
        assert_eq!(j, r#"{"train.speed":"m/s"}"#);
    }
}
