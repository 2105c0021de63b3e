//! An RTDE client: the version 2 handshake, recipes, start, data both ways.

use std::io::{ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpStream, ToSocketAddrs};
use std::time::{Duration, Instant};

use gauntlet_core::DriverError;

use super::rtde::{self, Recipe, Reply, Request, Value};

/// A connected RTDE session.
pub struct RtdeClient {
    stream: TcpStream,
    name: String,
    buf: Vec<u8>,
    chunk: Box<[u8; 8192]>,
    out: Vec<u8>,
    version: [u32; 4],
    timeout: Duration,
}

impl RtdeClient {
    /// Connect to `addr` (host:port), agree on protocol version 2 and read the controller's
    /// version, each step within `timeout`.
    pub fn connect(addr: &str, timeout: Duration) -> Result<Self, DriverError> {
        let name = format!("ur rtde://{addr}");
        let gone = |reason: String| DriverError::Disconnected {
            device: name.clone(),
            reason,
        };
        let sock: SocketAddr = addr
            .to_socket_addrs()
            .map_err(|e| gone(format!("cannot resolve: {e}")))?
            .next()
            .ok_or_else(|| gone("no address".into()))?;
        let stream = TcpStream::connect_timeout(&sock, timeout)
            .map_err(|e| gone(format!("cannot connect: {e}")))?;
        stream
            .set_nodelay(true)
            .and_then(|()| stream.set_read_timeout(Some(Duration::from_millis(20))))
            .map_err(|e| gone(e.to_string()))?;
        let mut c = Self {
            stream,
            name,
            buf: Vec::new(),
            chunk: Box::new([0; 8192]),
            out: Vec::new(),
            version: [0; 4],
            timeout,
        };
        match c.ask(&Request::ProtocolVersion(2), rtde::kind::PROTOCOL_VERSION)? {
            Reply::ProtocolVersion(true) => {}
            _ => return Err(c.refused("the controller does not speak RTDE protocol version 2")),
        }
        match c.ask(&Request::ControllerVersion, rtde::kind::CONTROLLER_VERSION)? {
            Reply::ControllerVersion(v) => c.version = v,
            other => return Err(c.bad(format!("`v` answered with {other:?}"))),
        }
        Ok(c)
    }

    /// The controller's version: major, minor, bugfix, build.
    pub fn controller_version(&self) -> [u32; 4] {
        self.version
    }

    /// The name used in errors.
    pub fn name(&self) -> &str {
        &self.name
    }

    fn refused(&self, reason: impl Into<String>) -> DriverError {
        DriverError::Refused {
            device: self.name.clone(),
            reason: reason.into(),
        }
    }

    fn bad(&self, reason: String) -> DriverError {
        DriverError::BadData {
            device: self.name.clone(),
            reason,
        }
    }

    fn gone(&self, reason: String) -> DriverError {
        DriverError::Disconnected {
            device: self.name.clone(),
            reason,
        }
    }

    /// Send a request.
    pub fn send(&mut self, r: &Request) -> Result<(), DriverError> {
        r.encode(&mut self.out);
        self.stream
            .write_all(&self.out)
            .map_err(|e| DriverError::Disconnected {
                device: self.name.clone(),
                reason: format!("writing: {e}"),
            })
    }

    /// The next package, waiting up to `wait`; `None` if none came.
    pub fn recv(&mut self, wait: Duration) -> Result<Option<Reply>, DriverError> {
        let deadline = Instant::now() + wait;
        loop {
            match rtde::split(&self.buf) {
                Ok(Some((kind, body, used))) => {
                    let r = Reply::decode(kind, body).map_err(|e| self.bad(e.to_string()));
                    self.buf.drain(..used);
                    return r.map(Some);
                }
                Ok(None) => {}
                Err(e) => return Err(self.bad(e.to_string())),
            }
            if Instant::now() >= deadline {
                return Ok(None);
            }
            match self.stream.read(&mut self.chunk[..]) {
                Ok(0) => return Err(self.gone("the controller closed the connection".into())),
                Ok(n) => self.buf.extend(&self.chunk[..n]),
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {}
                Err(e) => return Err(self.gone(format!("reading: {e}"))),
            }
        }
    }

    /// Send `r` and wait for the reply of type `kind` (data and messages in between are
    /// dropped: during set-up there are none worth keeping).
    fn ask(&mut self, r: &Request, kind: u8) -> Result<Reply, DriverError> {
        self.send(r)?;
        let deadline = Instant::now() + self.timeout;
        while Instant::now() < deadline {
            if let Some(reply) = self.recv(Duration::from_millis(20))? {
                let k = match &reply {
                    Reply::ProtocolVersion(_) => rtde::kind::PROTOCOL_VERSION,
                    Reply::ControllerVersion(_) => rtde::kind::CONTROLLER_VERSION,
                    Reply::SetupOutputs { .. } => rtde::kind::SETUP_OUTPUTS,
                    Reply::SetupInputs { .. } => rtde::kind::SETUP_INPUTS,
                    Reply::Start(_) => rtde::kind::START,
                    Reply::Pause(_) => rtde::kind::PAUSE,
                    Reply::Data { .. } | Reply::Text { .. } => continue,
                };
                if k == kind {
                    return Ok(reply);
                }
            }
        }
        Err(self.gone(format!(
            "no answer to `{}` within {:?}",
            kind as char, self.timeout
        )))
    }

    /// Ask for `names` at `frequency` Hz; an unknown name is an error naming it.
    pub fn setup_outputs(&mut self, frequency: f64, names: &[&str]) -> Result<Recipe, DriverError> {
        let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        let r = Request::SetupOutputs {
            frequency,
            names: names.clone(),
        };
        match self.ask(&r, rtde::kind::SETUP_OUTPUTS)? {
            Reply::SetupOutputs { recipe, types } => self.recipe(recipe, &names, &types, "output"),
            other => Err(self.bad(format!("`O` answered with {other:?}"))),
        }
    }

    /// Claim the inputs `names`; one held by another client (`IN_USE`) or unknown is an error.
    pub fn setup_inputs(&mut self, names: &[String]) -> Result<Recipe, DriverError> {
        match self.ask(
            &Request::SetupInputs(names.to_vec()),
            rtde::kind::SETUP_INPUTS,
        )? {
            Reply::SetupInputs { recipe, types } => self.recipe(recipe, names, &types, "input"),
            other => Err(self.bad(format!("`I` answered with {other:?}"))),
        }
    }

    fn recipe(
        &self,
        id: u8,
        names: &[String],
        types: &[String],
        what: &str,
    ) -> Result<Recipe, DriverError> {
        let refused: Vec<String> = names
            .iter()
            .zip(types)
            .filter(|(_, t)| *t == "NOT_FOUND" || *t == "IN_USE")
            .map(|(n, t)| format!("{n} ({t})"))
            .collect();
        if id == 0 || !refused.is_empty() {
            return Err(self.refused(format!(
                "{what} recipe refused: {}",
                if refused.is_empty() {
                    "no recipe id".to_owned()
                } else {
                    refused.join(", ")
                }
            )));
        }
        Recipe::from_reply(id, names, types).map_err(|e| self.bad(e))
    }

    /// Start the data streams.
    pub fn start(&mut self) -> Result<(), DriverError> {
        match self.ask(&Request::Start, rtde::kind::START)? {
            Reply::Start(true) => Ok(()),
            _ => Err(self.refused("the controller would not start the data streams")),
        }
    }

    /// Send one input package for `recipe`.
    pub fn send_inputs(&mut self, recipe: &Recipe, values: &[Value]) -> Result<(), DriverError> {
        let mut payload = Vec::with_capacity(recipe.payload_len());
        recipe.pack(values, &mut payload).map_err(|e| self.bad(e))?;
        self.send(&Request::Data {
            recipe: recipe.id,
            payload,
        })
    }

    /// A second handle on the connection, for writing inputs from another thread.
    pub fn try_clone_stream(&self) -> std::io::Result<TcpStream> {
        self.stream.try_clone()
    }
}
