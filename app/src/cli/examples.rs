//! The examples that end every subcommand's `--help` (one constant per subcommand, attached
//! with `#[command(after_help = …)]` where the subcommand is declared). Each is a line a user
//! can paste; `app/tests/cli_help.rs` checks that every subcommand has them.

/// `taskman demo`.
pub const DEMO: &str = "\
Examples:
  taskman demo
  taskman demo --seed 3 --object cylinder";

/// `taskman synth`.
pub const SYNTH: &str = "\
Examples:
  taskman synth --gesture XTP --mode 3 --cycles 3 --seed 4 --rate 90 --out xtp.csv
  taskman synth --session --seed 2 --out session.csv";

/// `taskman recognize`.
pub const RECOGNIZE: &str = "\
Examples:
  taskman recognize --input session.csv
  taskman recognize --input xtp.csv --mode 3 --json
  taskman recognize --input session.mcap --json";

/// `taskman check-urdf`.
pub const CHECK_URDF: &str = "\
Examples:
  taskman check-urdf builtin:dlr_hit_hand --json
  taskman check-urdf ../shared/hands/allegro_hand/allegro_hand_right.urdf --verify";

/// `taskman bench`.
pub const BENCH: &str = "\
Examples:
  taskman bench sim --scene grasp3 --json
  taskman bench link --json --keyed";

/// `taskman bench sim`.
pub const BENCH_SIM: &str = "\
Examples:
  taskman bench sim --json
  taskman bench sim --scene grasp3 --seconds 10";

/// `taskman bench link`.
pub const BENCH_LINK: &str = "\
Examples:
  taskman bench link
  taskman bench link --json --keyed";

/// `taskman bench lab`.
pub const BENCH_LAB: &str = "\
Examples:
  taskman bench lab --cells 8
  taskman bench lab --cells 4 --script \"FORM3,GRASP3,3:XTP,FORM3,STANDBY\" --json";

/// `taskman bench record`.
pub const BENCH_RECORD: &str = "\
Examples:
  taskman bench record
  taskman bench record --script \"FORM3,GRASP3,3:XTP,FORM3,STANDBY\" --json";

/// `taskman render`.
pub const RENDER: &str = "\
Examples:
  taskman render --out scene.png
  WGPU_BACKEND=vulkan taskman render --object box --width 1280 --height 720 --out scene.png";

/// `taskman window`.
pub const WINDOW: &str = "\
Examples:
  taskman window --seed 3 --object box
  taskman window --training --history ~/taskman-history.sqlite
  taskman window --frames 120 --frame-step 0.1 --screenshot window.png";

/// `taskman slave`.
pub const SLAVE: &str = "\
Examples:
  taskman slave --listen 0.0.0.0:7700 --output sim --control joint --json-status
  taskman slave --listen 127.0.0.1:7700 --output udp-joints:127.0.0.1:7800
  taskman slave --transport zenoh --lab lab1 --cell west --zenoh-listen tcp/0.0.0.0:7447";

/// `taskman master`.
pub const MASTER: &str = "\
Examples:
  taskman master --connect 127.0.0.1:7700 --input synthetic:3 --script session
  taskman master --connect 127.0.0.1:7700 --input cyberglove:/dev/ttyUSB0,sensors=18 --control joint
  taskman master --transport zenoh --lab lab1 --cell west --zenoh-connect tcp/10.0.0.2:7447 --operator ann";

/// `taskman lab`.
pub const LAB: &str = "\
Examples:
  taskman lab --lab lab1 --zenoh-connect tcp/10.0.0.1:7447
  taskman lab --lab lab1 --zenoh-connect tcp/10.0.0.1:7447 --json --duration 10
  taskman lab --lab lab1 --zenoh-mode router --zenoh-listen tcp/0.0.0.0:7447";

/// `taskman hand-emulator`.
pub const HAND_EMULATOR: &str = "\
Examples:
  taskman hand-emulator --udp 127.0.0.1:7800
  taskman hand-emulator --udp 127.0.0.1:7800 --object none --duration 60";

/// `taskman glove-emulator`.
pub const GLOVE_EMULATOR: &str = "\
Examples:
  taskman glove-emulator
  taskman glove-emulator --trace session.csv --link /tmp/glove
  taskman glove-emulator --sensors 18 --duration 60";

/// `taskman scenario`.
pub const SCENARIO: &str = "\
Examples:
  taskman scenario --tasks \"GRASP3,3:XTP:10mm,3:ZRN:15deg,STANDBY\" --record tasks.mcap --json
  taskman scenario --glove session.csv --record session.mcap --json
  taskman scenario --synthetic 3 --script \"FORM3,GRASP5,FORM3,STANDBY\" --control joint --record joint.mcap";

/// `taskman experiment`.
pub const EXPERIMENT: &str = "\
Examples:
  taskman experiment all --out report
  taskman experiment table3 --out t3 --operators 2 --seed 7
  taskman experiment fig12 --out drift --operators 10";

/// `taskman pass-marks`.
pub const PASS_MARKS: &str = "\
Examples:
  taskman pass-marks --out assets/training/pass_marks.json
  taskman pass-marks --lesson standby --operators 3 --out marks.json";
