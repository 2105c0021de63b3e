//! RTDE variable names and types, as UR's RTDE guide lists them (e-Series, software 5.x).

use super::rtde::ValueType;

/// Registers of each kind (0…47; 0–23 the lower range, 24–47 the upper).
pub const REGISTERS: usize = 48;

fn register(name: &str, prefix: &str) -> bool {
    name.strip_prefix(prefix)
        .and_then(|n| n.parse::<usize>().ok())
        .is_some_and(|n| n < REGISTERS)
}

fn bit_register(name: &str, prefix: &str) -> bool {
    name.strip_prefix(prefix)
        .and_then(|n| n.parse::<usize>().ok())
        .is_some_and(|n| (64..128).contains(&n))
}

/// The type of an input (client → controller) variable, if the controller has it.
pub fn input_type(name: &str) -> Option<ValueType> {
    use ValueType::*;
    if register(name, "input_int_register_") {
        return Some(Int32);
    }
    if register(name, "input_double_register_") {
        return Some(Double);
    }
    if bit_register(name, "input_bit_register_") {
        return Some(Bool);
    }
    Some(match name {
        "speed_slider_mask" => Uint32,
        "speed_slider_fraction" => Double,
        "standard_digital_output_mask"
        | "configurable_digital_output_mask"
        | "standard_digital_output"
        | "configurable_digital_output"
        | "standard_analog_output_mask"
        | "standard_analog_output_type"
        | "tool_digital_output_mask"
        | "tool_digital_output" => Uint8,
        "standard_analog_output_0" | "standard_analog_output_1" => Double,
        "input_bit_registers0_to_31" | "input_bit_registers32_to_63" => Uint32,
        "external_force_torque" => Vector6d,
        _ => return None,
    })
}

/// The type of an output (controller → client) variable, if the controller has it. Inputs can
/// be read back as outputs.
pub fn output_type(name: &str) -> Option<ValueType> {
    use ValueType::*;
    if register(name, "output_int_register_") {
        return Some(Int32);
    }
    if register(name, "output_double_register_") {
        return Some(Double);
    }
    if bit_register(name, "output_bit_register_") {
        return Some(Bool);
    }
    if let Some(t) = input_type(name) {
        return Some(t);
    }
    Some(match name {
        "timestamp"
        | "actual_execution_time"
        | "speed_scaling"
        | "target_speed_fraction"
        | "actual_momentum"
        | "actual_main_voltage"
        | "actual_robot_voltage"
        | "actual_robot_current"
        | "standard_analog_input0"
        | "standard_analog_input1"
        | "standard_analog_output0"
        | "standard_analog_output1"
        | "io_current"
        | "tool_analog_input0"
        | "tool_analog_input1"
        | "tool_output_current"
        | "tool_temperature"
        | "tcp_force_scalar"
        | "payload"
        | "joint_position_deviation_ratio"
        | "collision_detection_ratio" => Double,
        "target_q"
        | "target_qd"
        | "target_qdd"
        | "target_current"
        | "target_moment"
        | "actual_q"
        | "actual_qd"
        | "actual_qdd"
        | "actual_current"
        | "actual_current_as_torque"
        | "actual_current_window"
        | "joint_control_output"
        | "actual_TCP_pose"
        | "actual_TCP_speed"
        | "actual_TCP_force"
        | "target_TCP_pose"
        | "target_TCP_speed"
        | "joint_temperatures"
        | "actual_joint_voltage"
        | "ft_raw_wrench"
        | "payload_inertia" => Vector6d,
        "actual_tool_accelerometer" | "elbow_position" | "elbow_velocity" | "payload_cog" => {
            Vector3d
        }
        "robot_mode" | "safety_mode" | "safety_status" | "tool_output_voltage" => Int32,
        "joint_mode" => Vector6Int32,
        "actual_digital_input_bits" | "actual_digital_output_bits" => Uint64,
        "runtime_state"
        | "robot_status_bits"
        | "safety_status_bits"
        | "analog_io_types"
        | "euromap67_input_bits"
        | "euromap67_output_bits"
        | "tool_mode"
        | "tool_analog_input_types"
        | "output_bit_registers0_to_31"
        | "output_bit_registers32_to_63"
        | "script_control_line"
        | "tool_output_mode" => Uint32,
        "tool_digital_output0_mode" | "tool_digital_output1_mode" => Uint8,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registers_are_typed_by_range() {
        assert_eq!(input_type("input_int_register_0"), Some(ValueType::Int32));
        assert_eq!(
            input_type("input_double_register_47"),
            Some(ValueType::Double)
        );
        assert_eq!(input_type("input_double_register_48"), None);
        assert_eq!(input_type("input_bit_register_64"), Some(ValueType::Bool));
        assert_eq!(input_type("input_bit_register_63"), None);
        assert_eq!(
            output_type("output_int_register_24"),
            Some(ValueType::Int32)
        );
        assert_eq!(output_type("input_int_register_24"), Some(ValueType::Int32));
        assert_eq!(output_type("actual_q"), Some(ValueType::Vector6d));
        assert_eq!(output_type("actual_qq"), None);
    }
}
