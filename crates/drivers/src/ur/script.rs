//! Gauntlet's URScript: joint velocities from RTDE input registers, through `speedj`, stopped
//! by the script itself when the registers stop changing.
//!
//! The upper register range (24…) is used so that a tool holding the lower range (ur_rtde's
//! default, a PolyScope program) can run beside it.

/// The comment that identifies the script (the fake controller runs it natively).
pub const SCRIPT_MARKER: &str = "# gauntlet-speedj v1";
/// First register used: int 24 is the sequence number, int 25 the mode (1 move, 0 stop),
/// doubles 24…29 the joint velocities (rad/s), double 30 the acceleration (rad/s²).
pub const FIRST_REGISTER: usize = 24;
/// Controller ticks (2 ms) without a new sequence number before the script stops the arm.
pub const STALE_TICKS: u32 = 25;
/// `stopj` deceleration, rad/s².
pub const STOP_ACCELERATION: f64 = 4.0;

/// The sequence-number register's RTDE name.
pub fn seq_register() -> String {
    format!("input_int_register_{FIRST_REGISTER}")
}
/// The mode register's RTDE name.
pub fn mode_register() -> String {
    format!("input_int_register_{}", FIRST_REGISTER + 1)
}
/// Joint `j`'s velocity register.
pub fn qd_register(j: usize) -> String {
    format!("input_double_register_{}", FIRST_REGISTER + j)
}
/// The acceleration register.
pub fn acceleration_register() -> String {
    format!("input_double_register_{}", FIRST_REGISTER + 6)
}

/// The program sent to port 30002.
pub fn program() -> String {
    let r = FIRST_REGISTER;
    let qd: Vec<String> = (0..6)
        .map(|j| format!("read_input_float_register({})", r + j))
        .collect();
    format!(
        "def gauntlet_speedj():
  {SCRIPT_MARKER}
  last = -2147483648
  stale = 0
  while True:
    seq = read_input_integer_register({r})
    if seq == last:
      stale = stale + 1
    else:
      stale = 0
      last = seq
    end
    if stale > {STALE_TICKS} or read_input_integer_register({mode}) != 1:
      stopj({STOP_ACCELERATION})
      sync()
    else:
      speedj([{qd}], read_input_float_register({acc}), 0.002)
    end
  end
end
",
        mode = r + 1,
        qd = qd.join(", "),
        acc = r + 6
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_program_reads_the_registers_the_driver_writes() {
        let p = program();
        assert!(p.starts_with("def gauntlet_speedj():\n  # gauntlet-speedj v1\n"));
        assert!(p.contains("read_input_integer_register(24)"));
        assert!(p.contains("read_input_float_register(29)"));
        assert!(p.contains("read_input_float_register(30), 0.002"));
        assert!(p.trim_end().ends_with("end"));
        assert_eq!(seq_register(), "input_int_register_24");
        assert_eq!(qd_register(5), "input_double_register_29");
    }
}
