//! How the link's datagrams travel, once: UDP (the paper's point-to-point link) or the lab's
//! Zenoh network (feature `zenoh`). The bytes are the same either way — the link
//! (`tasklib::link`: freshness, rate, hold, session keys) runs end to end above the carrier.

use std::fmt;
use std::io;
use std::net::{SocketAddr, UdpSocket};
use std::time::Instant;

/// Why `--transport zenoh`, `taskman lab` or the window's Zenoh choice cannot work in this
/// build (one sentence for the CLI and the window).
pub const NO_ZENOH: &str = "this taskman was built without the `zenoh` feature, so it has no \
    lab network: build it with `cargo build --release -p taskman --features zenoh` (or use \
    --transport udp)";

/// A cell of the lab network for a master to command, as the window's panels name it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CellTarget {
    /// The lab's name.
    pub lab: String,
    /// Zenoh endpoints to connect to (`tcp/HOST:PORT`); none: only what the config finds.
    pub connect: Vec<String>,
    /// The cell.
    pub cell: String,
    /// The operator the cell's master token names.
    pub operator: String,
    /// Whether to take the cell over from a master that commands it now.
    pub take_over: bool,
}

impl CellTarget {
    /// The master's end of the cell, on `session` (the window's lab session, when it has one
    /// for this lab and these endpoints) or on a session of its own (peer mode, the endpoints
    /// given): refused if the cell has a master already and this target does not take over.
    #[cfg(feature = "zenoh")]
    pub fn open(&self, session: Option<&lab::Lab>) -> Result<zenoh::ZenohMaster, lab::Error> {
        let own;
        let lab = match session {
            Some(l) => l,
            None => {
                own = lab::Lab::open(&lab::LabConfig {
                    connect: self.connect.clone(),
                    ..lab::LabConfig::new(&self.lab)
                })?;
                &own
            }
        };
        zenoh::ZenohMaster::open(lab, &self.cell, &self.operator, self.take_over)
    }
}

/// Where a datagram came from, to answer it there.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Peer {
    /// A UDP address.
    Udp(SocketAddr),
    /// The cell's other end on the lab network (one master, one slave per cell).
    Cell(String),
}

impl fmt::Display for Peer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Udp(a) => write!(f, "{a}"),
            Self::Cell(c) => write!(f, "cell {c}"),
        }
    }
}

/// Sends datagrams and takes in those that arrived. Times are the caller's `Instant`s.
pub trait Carrier: fmt::Debug + Send {
    /// Sends one datagram to `to` (a carrier with one peer ignores it; a UDP listener needs
    /// it); returns the bytes sent.
    fn send(&mut self, bytes: &[u8], to: Option<&Peer>) -> io::Result<usize>;

    /// One datagram into `buf`, waiting until `deadline` (`None`: not at all); `Ok(None)` when
    /// none arrived.
    fn recv(
        &mut self,
        buf: &mut [u8],
        deadline: Option<Instant>,
    ) -> io::Result<Option<(usize, Peer)>>;

    /// Waits until a datagram is there or `deadline` passed; returns whether one is.
    fn wait(&mut self, deadline: Instant) -> io::Result<bool>;

    /// Where the other end is, in a few words (`udp 10.0.0.2:7700`, `zenoh lab/cell`).
    fn describe(&self) -> String;

    /// Whether the other end is there, where the carrier can tell (`None`: it cannot — UDP).
    fn peer_alive(&mut self) -> Option<bool> {
        None
    }

    /// The operator who took this master's cell over, if one did (never, over UDP).
    fn taken_over(&mut self) -> Option<String> {
        None
    }

    /// The operator of the master at the other end, where the carrier knows it.
    fn operator(&mut self) -> Option<String> {
        None
    }

    /// Publishes this end's JSON status to the lab (`taskman lab`); nothing over UDP.
    fn publish_status(&self, _json: &[u8]) {}

    /// Publishes the hand's joint state and the object's pose as CDR ROS 2 messages
    /// (`sensor_msgs/msg/JointState`, `geometry_msgs/msg/PoseStamped`); nothing over UDP.
    fn publish_ros(&self, _joints: &[u8], _pose: Option<&[u8]>) {}

    /// Whether this carrier is on the lab network (status, ROS messages worth making).
    fn is_lab(&self) -> bool {
        false
    }
}

/// UDP: a master's socket connected to its slave, or a slave's listening socket.
#[derive(Debug)]
pub struct UdpCarrier {
    socket: UdpSocket,
    remote: Option<SocketAddr>,
}

impl UdpCarrier {
    /// A non-blocking socket aimed at `remote` (the master's end).
    pub fn connect(remote: SocketAddr) -> io::Result<Self> {
        let local: SocketAddr = if remote.is_ipv4() {
            ([0, 0, 0, 0], 0).into()
        } else {
            (std::net::Ipv6Addr::UNSPECIFIED, 0).into()
        };
        let socket = UdpSocket::bind(local)?;
        socket.connect(remote)?;
        socket.set_nonblocking(true)?;
        Ok(Self {
            socket,
            remote: Some(remote),
        })
    }

    /// A non-blocking socket bound to `listen` (the slave's end).
    pub fn listen(listen: SocketAddr) -> io::Result<Self> {
        let socket = UdpSocket::bind(listen)?;
        socket.set_nonblocking(true)?;
        Ok(Self {
            socket,
            remote: None,
        })
    }

    /// The address the socket is bound to.
    pub fn local_addr(&self) -> io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    /// The socket.
    pub const fn socket(&self) -> &UdpSocket {
        &self.socket
    }
}

impl Carrier for UdpCarrier {
    fn send(&mut self, bytes: &[u8], to: Option<&Peer>) -> io::Result<usize> {
        match (to, self.remote) {
            (Some(Peer::Udp(a)), None) => self.socket.send_to(bytes, a),
            (_, Some(_)) => self.socket.send(bytes),
            _ => Err(io::Error::new(
                io::ErrorKind::NotConnected,
                "no UDP peer to send to",
            )),
        }
    }

    fn recv(
        &mut self,
        buf: &mut [u8],
        deadline: Option<Instant>,
    ) -> io::Result<Option<(usize, Peer)>> {
        let deadline = deadline.unwrap_or_else(Instant::now);
        Ok(crate::cli::net::recv_until(&self.socket, buf, deadline)?
            .map(|(n, a)| (n, Peer::Udp(a))))
    }

    fn wait(&mut self, deadline: Instant) -> io::Result<bool> {
        crate::cli::net::wait_readable(&self.socket, deadline)
    }

    fn describe(&self) -> String {
        match (self.remote, self.socket.local_addr()) {
            (Some(r), _) => format!("udp {r}"),
            (None, Ok(l)) => format!("udp {l}"),
            (None, Err(_)) => "udp".into(),
        }
    }
}

/// The lab's Zenoh network: a master's or a slave's end of a cell.
#[cfg(feature = "zenoh")]
pub mod zenoh {
    use super::{Carrier, Peer, io};
    use std::time::{Duration, Instant};

    /// How long a master asks the lab whether its cell has a master already.
    pub const ASK: Duration = Duration::from_millis(500);

    fn lab_err(e: &lab::Error) -> io::Error {
        match e {
            lab::Error::TakenOver { .. } => {
                io::Error::new(io::ErrorKind::PermissionDenied, e.to_string())
            }
            _ => io::Error::other(e.to_string()),
        }
    }

    fn copy(bytes: &[u8], buf: &mut [u8]) -> usize {
        let n = bytes.len().min(buf.len());
        buf[..n].copy_from_slice(&bytes[..n]);
        n
    }

    /// A master's end of a cell.
    #[derive(Debug)]
    pub struct ZenohMaster {
        carrier: lab::MasterCarrier,
        pending: Option<Vec<u8>>,
    }

    impl ZenohMaster {
        /// Wraps `carrier`.
        pub const fn new(carrier: lab::MasterCarrier) -> Self {
            Self {
                carrier,
                pending: None,
            }
        }

        /// Binds a master of `operator` to `cell` on `lab` (asking for [`ASK`] who commands
        /// it): refused while it has a master, unless `take_over`.
        pub fn open(
            lab: &lab::Lab,
            cell: &str,
            operator: &str,
            take_over: bool,
        ) -> lab::Result<Self> {
            lab::MasterCarrier::open(lab, cell, operator, take_over, ASK).map(Self::new)
        }

        /// The cell's carrier (its status, its keys).
        pub const fn carrier(&self) -> &lab::MasterCarrier {
            &self.carrier
        }
    }

    impl Carrier for ZenohMaster {
        fn send(&mut self, bytes: &[u8], _to: Option<&Peer>) -> io::Result<usize> {
            self.carrier.send(bytes).map_err(|e| lab_err(&e))?;
            Ok(bytes.len())
        }

        fn recv(
            &mut self,
            buf: &mut [u8],
            deadline: Option<Instant>,
        ) -> io::Result<Option<(usize, Peer)>> {
            let got = match self.pending.take() {
                Some(p) => Some(p),
                None => self.carrier.recv(deadline),
            };
            // The cell's name only for a datagram that came (this is polled every cycle).
            Ok(got.map(|b| {
                let cell = self.carrier.keys().cell.clone();
                (copy(&b, buf), Peer::Cell(cell))
            }))
        }

        fn wait(&mut self, deadline: Instant) -> io::Result<bool> {
            if self.pending.is_none() {
                self.pending = self.carrier.recv(Some(deadline));
            }
            Ok(self.pending.is_some())
        }

        fn describe(&self) -> String {
            let k = self.carrier.keys();
            format!("zenoh {}/{}", k.lab, k.cell)
        }

        fn peer_alive(&mut self) -> Option<bool> {
            match self.carrier.slave() {
                lab::PeerState::Never => None,
                lab::PeerState::Alive => Some(true),
                lab::PeerState::Lost(_) => Some(false),
            }
        }

        fn taken_over(&mut self) -> Option<String> {
            self.carrier.taken_over().map(str::to_string)
        }

        fn publish_status(&self, json: &[u8]) {
            // A status lost while the session closes is no fault of the link.
            let _ = self.carrier.publish_status(json);
        }

        fn is_lab(&self) -> bool {
            true
        }
    }

    /// A slave's end of a cell.
    #[derive(Debug)]
    pub struct ZenohSlave {
        carrier: lab::SlaveCarrier,
    }

    impl ZenohSlave {
        /// Wraps `carrier`.
        pub const fn new(carrier: lab::SlaveCarrier) -> Self {
            Self { carrier }
        }

        /// The cell's carrier (its status, joints and pose publishers).
        pub const fn carrier(&self) -> &lab::SlaveCarrier {
            &self.carrier
        }

        /// The operator of the cell's master, while one is there.
        pub fn master(&mut self) -> Option<String> {
            self.carrier.master().map(str::to_string)
        }
    }

    impl Carrier for ZenohSlave {
        fn send(&mut self, bytes: &[u8], _to: Option<&Peer>) -> io::Result<usize> {
            self.carrier.send(bytes).map_err(|e| lab_err(&e))?;
            Ok(bytes.len())
        }

        fn recv(
            &mut self,
            buf: &mut [u8],
            deadline: Option<Instant>,
        ) -> io::Result<Option<(usize, Peer)>> {
            // The cell's name only for a datagram that came (this is polled every cycle).
            Ok(self.carrier.recv(deadline).map(|b| {
                let cell = self.carrier.keys().cell.clone();
                (copy(&b, buf), Peer::Cell(cell))
            }))
        }

        fn wait(&mut self, _deadline: Instant) -> io::Result<bool> {
            Ok(false)
        }

        fn describe(&self) -> String {
            let k = self.carrier.keys();
            format!("zenoh {}/{}", k.lab, k.cell)
        }

        fn operator(&mut self) -> Option<String> {
            self.master()
        }

        fn publish_status(&self, json: &[u8]) {
            let _ = self.carrier.publish_status(json);
        }

        fn publish_ros(&self, joints: &[u8], pose: Option<&[u8]>) {
            let _ = self.carrier.publish_joints(joints);
            if let Some(p) = pose {
                let _ = self.carrier.publish_pose(p);
            }
        }

        fn is_lab(&self) -> bool {
            true
        }
    }
}
