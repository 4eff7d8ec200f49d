#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The gilrs-backed gamepad source (feature `gamepad`): starts, reports whether a pad is
//! connected, and samples the mapping on the host clock. Without a pad it holds the open hand.
#![cfg(feature = "gamepad")]

use std::time::{Duration, Instant};

use handyman::glove::source::{Connection, GloveSource, SourcePoll};
use handyman::poses;
use inputs::gamepad::{GamepadSource, MapperConfig};

#[test]
fn gamepad_source_samples_the_mapping() {
    let mut src = match GamepadSource::open(MapperConfig::default(), 100.0) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("skipping: gilrs cannot start here: {e}");
            return;
        }
    };
    let h = src.health();
    match h.connection {
        Connection::Disconnected => assert!(h.detail.contains("no gamepad"), "{h:?}"),
        _ => eprintln!("a gamepad is connected: {}", h.detail),
    }
    let deadline = Instant::now() + Duration::from_secs(5);
    let mut got = Vec::new();
    while got.len() < 3 && Instant::now() < deadline {
        match src.poll().unwrap() {
            SourcePoll::Sample(s) => got.push(s),
            SourcePoll::Pending => std::thread::yield_now(),
            SourcePoll::Finished => panic!("a gamepad never finishes"),
        }
    }
    assert_eq!(got.len(), 3, "samples within 5 s");
    assert!(got.windows(2).all(|w| w[1].t > w[0].t));
    if h.connection == Connection::Disconnected {
        assert_eq!(got[2].values, poses::open_hand());
    }
    assert!(GamepadSource::open(MapperConfig::default(), 0.0).is_err());
}
