//! Zenoh configurations: the robot listens, authenticates every peer by user name and password,
//! and lets only the operator publish commands; clients connect with their credentials.

use std::io::Read;
use std::path::{Path, PathBuf};

use crate::NetError;
use crate::keys::{self, HandAction};

/// The identity allowed to command the robot.
pub const OPERATOR: &str = "operator";
/// An identity that may read states and ask collision checks, never command.
pub const VIEWER: &str = "viewer";

/// A user name and its password (a credentials file holds `user:password` on one line).
#[derive(Clone, PartialEq, Eq)]
pub struct Credentials {
    /// User name.
    pub user: String,
    /// Password.
    pub password: String,
}

impl std::fmt::Debug for Credentials {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Credentials {{ user: {:?}, password: <hidden> }}",
            self.user
        )
    }
}

impl Credentials {
    /// Read `user:password` from `path`.
    pub fn from_file(path: &Path) -> Result<Self, NetError> {
        let text = std::fs::read_to_string(path).map_err(|e| NetError::Credentials {
            path: path.to_owned(),
            why: e.to_string(),
        })?;
        Self::parse(text.trim_end()).map_err(|why| NetError::Credentials {
            path: path.to_owned(),
            why,
        })
    }

    /// Parse `user:password`.
    pub fn parse(line: &str) -> Result<Self, String> {
        match line.split_once(':') {
            Some((u, p)) if !u.is_empty() && !p.is_empty() && !line.contains('\n') => Ok(Self {
                user: u.to_owned(),
                password: p.to_owned(),
            }),
            _ => Err("expected one line `user:password`".into()),
        }
    }
}

/// Files `gauntlet keys` writes: the robot's dictionary of users and one credentials file per
/// identity.
#[derive(Debug, Clone)]
pub struct KeyFiles {
    /// `users.txt`: `user:password` per line, for the robot.
    pub dictionary: PathBuf,
    /// `operator.cred`.
    pub operator: PathBuf,
    /// `viewer.cred`.
    pub viewer: PathBuf,
}

fn random_password() -> Result<String, NetError> {
    let mut b = [0u8; 18];
    std::fs::File::open("/dev/urandom")
        .and_then(|mut f| f.read_exact(&mut b))
        .map_err(|e| NetError::Keys(format!("reading /dev/urandom: {e}")))?;
    Ok(b.iter().map(|x| format!("{x:02x}")).collect())
}

/// Make fresh random passwords for the operator and a viewer in `dir` (created if missing;
/// the files are readable by their owner only).
pub fn make_keys(dir: &Path) -> Result<KeyFiles, NetError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| NetError::Keys(format!("creating {}: {e}", dir.display())))?;
    let op = Credentials {
        user: OPERATOR.into(),
        password: random_password()?,
    };
    let viewer = Credentials {
        user: VIEWER.into(),
        password: random_password()?,
    };
    let files = KeyFiles {
        dictionary: dir.join("users.txt"),
        operator: dir.join("operator.cred"),
        viewer: dir.join("viewer.cred"),
    };
    let write = |path: &Path, text: String| {
        use std::os::unix::fs::OpenOptionsExt;
        std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .mode(0o600)
            .open(path)
            .and_then(|mut f| std::io::Write::write_all(&mut f, text.as_bytes()))
            .map_err(|e| NetError::Keys(format!("writing {}: {e}", path.display())))
    };
    write(
        &files.dictionary,
        format!(
            "{}:{}\n{}:{}\n",
            op.user, op.password, viewer.user, viewer.password
        ),
    )?;
    write(&files.operator, format!("{}:{}\n", op.user, op.password))?;
    write(
        &files.viewer,
        format!("{}:{}\n", viewer.user, viewer.password),
    )?;
    Ok(files)
}

fn quote(s: &str) -> String {
    serde_json::Value::String(s.to_owned()).to_string()
}

fn list(keys: impl Iterator<Item = String>) -> String {
    keys.map(|k| quote(&k)).collect::<Vec<_>>().join(", ")
}

/// The robot's configuration: a router listening on `listen` (e.g. `tcp/0.0.0.0:7447`),
/// every peer authenticated against `dictionary`, and access control that denies by default:
/// the operator may publish commands, read states, ask checks and send the hand's goals; a
/// viewer may only read (states, the goals' feedback) and ask checks; anyone else, nothing.
/// (A Zenoh 1.x client sends a publication only where it has learnt of a subscriber, so the
/// robot's command subscriber is announced to the operator alone: a viewer's commands are
/// stopped on its own side, and by the ingress rule if sent anyway.)
pub fn robot_config(listen: &str, dictionary: &Path) -> String {
    let state = [keys::joint_states(), keys::status()];
    let state_keys = list(state.into_iter());
    format!(
        r#"{{
  mode: "router",
  listen: {{ endpoints: [{listen}] }},
  scouting: {{ multicast: {{ enabled: false }}, gossip: {{ enabled: false }} }},
  transport: {{ auth: {{ usrpwd: {{ dictionary_file: {dict} }} }} }},
  access_control: {{
    enabled: true,
    default_permission: "deny",
    rules: [
      {{ id: "command", messages: ["put"], flows: ["ingress"], permission: "allow",
         key_exprs: [{command}] }},
      {{ id: "command_route", messages: ["declare_subscriber"], flows: ["egress"], permission: "allow",
         key_exprs: [{command}] }},
      {{ id: "read_state", messages: ["declare_subscriber"], flows: ["ingress"], permission: "allow",
         key_exprs: [{state_keys}] }},
      {{ id: "send_state", messages: ["put"], flows: ["egress"], permission: "allow",
         key_exprs: [{state_keys}] }},
      {{ id: "ask_check", messages: ["query"], flows: ["ingress"], permission: "allow",
         key_exprs: [{check}] }},
      {{ id: "check_route", messages: ["declare_queryable"], flows: ["egress"], permission: "allow",
         key_exprs: [{check}] }},
      {{ id: "answer_check", messages: ["reply"], flows: ["egress"], permission: "allow",
         key_exprs: [{check}] }},
      {{ id: "send_goal", messages: ["query"], flows: ["ingress"], permission: "allow",
         key_exprs: [{goal_keys}] }},
      {{ id: "goal_route", messages: ["declare_queryable"], flows: ["egress"], permission: "allow",
         key_exprs: [{goal_keys}] }},
      {{ id: "answer_goal", messages: ["reply"], flows: ["egress"], permission: "allow",
         key_exprs: [{goal_keys}] }},
      {{ id: "read_feedback", messages: ["declare_subscriber"], flows: ["ingress"], permission: "allow",
         key_exprs: [{feedback_keys}] }},
      {{ id: "send_feedback", messages: ["put"], flows: ["egress"], permission: "allow",
         key_exprs: [{feedback_keys}] }},
    ],
    subjects: [
      {{ id: "operator", usernames: [{op}] }},
      {{ id: "viewer", usernames: [{viewer}] }},
    ],
    policies: [
      {{ rules: ["command", "command_route", "read_state", "send_state", "ask_check", "check_route", "answer_check", "send_goal", "goal_route", "answer_goal", "read_feedback", "send_feedback"], subjects: ["operator"] }},
      {{ rules: ["read_state", "send_state", "ask_check", "check_route", "answer_check", "read_feedback", "send_feedback"], subjects: ["viewer"] }},
    ],
  }},
}}"#,
        listen = quote(listen),
        dict = quote(&dictionary.display().to_string()),
        command = quote(&keys::command()),
        check = quote(&keys::check()),
        goal_keys = list(
            HandAction::ALL
                .iter()
                .flat_map(|a| [a.key("send_goal"), a.key("get_result")])
        ),
        feedback_keys = list(HandAction::ALL.iter().map(|a| a.key("feedback"))),
        op = quote(OPERATOR),
        viewer = quote(VIEWER),
    )
}

/// A client's configuration: connect to `connect` (e.g. `tcp/127.0.0.1:7447`) as `who`.
pub fn client_config(connect: &str, who: &Credentials) -> String {
    format!(
        r#"{{
  mode: "client",
  connect: {{ endpoints: [{connect}] }},
  scouting: {{ multicast: {{ enabled: false }}, gossip: {{ enabled: false }} }},
  transport: {{ auth: {{ usrpwd: {{ user: {user}, password: {password} }} }} }},
}}"#,
        connect = quote(connect),
        user = quote(&who.user),
        password = quote(&who.password),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_configurations_are_valid_zenoh_configurations() {
        let r = robot_config("tcp/127.0.0.1:7447", Path::new("/tmp/users.txt"));
        zenoh::Config::from_json5(&r).expect("robot config");
        let c = client_config(
            "tcp/127.0.0.1:7447",
            &Credentials::parse("operator:x\"y").expect("parses"),
        );
        zenoh::Config::from_json5(&c).expect("client config");
    }

    #[test]
    fn credentials_parse_and_hide_the_password() {
        let c = Credentials::parse("viewer:s3cret").expect("valid");
        assert_eq!(c.user, "viewer");
        assert!(!format!("{c:?}").contains("s3cret"));
        for bad in ["", "viewer", ":pw", "viewer:", "a:b\nc:d"] {
            assert!(Credentials::parse(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn keys_are_fresh_and_private() {
        use std::os::unix::fs::PermissionsExt;
        let dir = std::env::temp_dir().join(format!("gauntlet-keys-{}", std::process::id()));
        let a = make_keys(&dir).expect("keys");
        let first = std::fs::read_to_string(&a.operator).expect("operator");
        let b = make_keys(&dir).expect("keys again");
        assert_ne!(
            first,
            std::fs::read_to_string(&b.operator).expect("operator")
        );
        let mode = std::fs::metadata(&b.dictionary)
            .expect("meta")
            .permissions()
            .mode();
        assert_eq!(mode & 0o777, 0o600);
        assert_eq!(
            Credentials::from_file(&b.viewer).expect("viewer").user,
            VIEWER
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
