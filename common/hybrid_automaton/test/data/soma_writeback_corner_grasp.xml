<HybridAutomaton name="grasp_corner_pile_0" current_control_mode="approach">
	<ControlMode name="approach">
		<ControlSet type="NakamuraControlSet" name="approach_set" js_kd="[7,1]2;4;2;0.8;0.2;0.2;0.02" js_kp="[7,1]300;200;150;20;10;10;10">
			<Controller type="InterpolatedHTransformController" name="go_to_pre_approach" goal="[4,4]-0.6110769097938922,0.7071742168045837,0.35565381679882363,-0.0957222315250797;-0.6126724344268105,-0.7070362721546339,0.35317445823729127,-0.005926155808446456;0.5012160197063469,-0.0020825331935461966,0.8653196892739842,0.11060066539702836;0,0,0,1" goal_is_relative="0" kp="[6,1]0;0;0;0;0;0" kv="[6,1]10;10;10;10;10;10" completion_times="[0,0]" v_max="[2,1]0.1;0.5" a_max="[0,0]" reinterpolation="0" priority="1" interpolation_type="cubic" operational_frame="EE" reference_frame="world" role="cartesian_move" />
			<Controller type="SoftHandController" name="open_hand" goal="[6,2]-1,0;-1,0;-1,0;-1,0;-1,0;-1,0" goal_is_relative="1" kp="[0,0]" kv="[0,0]" completion_times="[0,0]" v_max="[0,0]" a_max="[0,0]" reinterpolation="0" priority="0" role="hand_open" valve_times="[6,2]0,2;0,2;0,2;0,2;0,2;0,2" />
		</ControlSet>
	</ControlMode>
	<ControlSwitch name="pre_approach_reached" source="approach" target="descend">
		<JumpCondition controller="go_to_pre_approach" jump_criterion="4" norm_weights="[2,1]0.1;1" epsilon="0.005" goal_is_relative="0" negate="0">
			<Sensor type="FramePoseSensor" frame_id="EE" reference_frame="world" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="approach_joint_speed_limit" source="approach" target="safety_stop">
		<JumpCondition goal="[7,1]0;0;0;0;0;0;0" jump_criterion="2" norm_weights="[7,1]0.333333;0.333333;0.333333;0.333333;0.333333;0.333333;0.25" epsilon="1" goal_is_relative="0" negate="1">
			<Sensor type="JointVelocitySensor" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="approach_force_limit" source="approach" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]1;1;1;0;0;0" epsilon="35" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="approach_torque_limit" source="approach" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]0;0;0;1;1;1" epsilon="2" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlMode name="descend">
		<ControlSet type="NakamuraControlSet" name="descend_set" js_kd="[7,1]2;4;2;0.8;0.2;0.2;0.02" js_kp="[7,1]300;200;150;20;10;10;10">
			<Controller type="InterpolatedHTransformController" name="guarded_descent" goal="[4,4]1,0,0,-0.00037001781055979777;0,1,0,7.17246618157026e-05;0,0,1,-0.1499995264738951;0,0,0,1" goal_is_relative="1" kp="[6,1]0;0;0;0;0;0" kv="[6,1]10;10;10;10;10;10" completion_times="[0,0]" v_max="[2,1]0.1;0.5" a_max="[0,0]" reinterpolation="0" priority="1" interpolation_type="linear" operational_frame="EE" reference_frame="world" role="guarded_move" />
		</ControlSet>
	</ControlMode>
	<ControlSwitch name="support_contact" source="descend" target="slide">
		<JumpCondition goal="[6,1]0;0;5;0;0;0" jump_criterion="5" norm_weights="[6,1]0;0;1;0;0;0" epsilon="0" goal_is_relative="1" negate="0">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]0.190299,-0.981723,0.00246679,0;0.981726,0.190298,-0.000478164,0;0,0.0025127,0.999997,0;0,0,0,1" frame_id="world" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="descend_joint_speed_limit" source="descend" target="safety_stop">
		<JumpCondition goal="[7,1]0;0;0;0;0;0;0" jump_criterion="2" norm_weights="[7,1]0.333333;0.333333;0.333333;0.333333;0.333333;0.333333;0.25" epsilon="1" goal_is_relative="0" negate="1">
			<Sensor type="JointVelocitySensor" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="descend_force_limit" source="descend" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]1;1;1;0;0;0" epsilon="35" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="descend_torque_limit" source="descend" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]0;0;0;1;1;1" epsilon="2" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlMode name="slide">
		<ControlSet type="NakamuraControlSet" name="slide_set" js_kd="[7,1]2;4;2;0.8;0.2;0.2;0.02" js_kp="[7,1]300;200;150;20;10;10;10">
			<Controller type="ForceHTransformController" name="slide_into_pile" goal="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" goal_is_relative="1" kp="[6,1]0;0;0;0;0;0" kv="[6,1]10;10;10;10;10;10" completion_times="[0,0]" v_max="[2,1]0.1;0.5" a_max="[0,0]" reinterpolation="0" priority="1" desired_displacement="[4,4]1,0,0,0.08660254037844389;0,1,0,2.3409026046793472e-18;0,0,1,-0.05;0,0,0,1" desired_distance="0.3" desired_force_dimension="[6,1]-0.49999999999999994;4.336808689942018e-19;-0.8660254037844386;0;0;0" desired_max_force="-2" desired_min_force="-4" force_gradient="[4,4]1,0,0,-0.0024999999999999996;0,1,0,2.168404344971009e-21;0,0,1,-0.004330127018922193;0,0,0,1" interpolation_type="linear" operational_frame="EE" reference_frame="EE" role="slide" />
		</ControlSet>
	</ControlMode>
	<ControlSwitch name="grasp_force" source="slide" target="grasp">
		<JumpCondition goal="[6,1]0;0;17;0;0;0" jump_criterion="5" norm_weights="[6,1]0;0;1;0;0;0" epsilon="0" goal_is_relative="1" negate="0">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]-0.707178,0.000994065,0.707035,0;0.707036,0.000994265,0.707177,0;0,0.999999,-0.00140596,0;0,0,0,1" frame_id="world" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="slide_distance" source="slide" target="grasp">
		<JumpCondition goal="[3,1]0;0;0" jump_criterion="1" epsilon="0.295" goal_is_relative="1" negate="1">
			<Sensor type="FrameDisplacementSensor" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="slide_joint_speed_limit" source="slide" target="safety_stop">
		<JumpCondition goal="[7,1]0;0;0;0;0;0;0" jump_criterion="2" norm_weights="[7,1]0.333333;0.333333;0.333333;0.333333;0.333333;0.333333;0.25" epsilon="1" goal_is_relative="0" negate="1">
			<Sensor type="JointVelocitySensor" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="slide_force_limit" source="slide" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]1;1;1;0;0;0" epsilon="35" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="slide_torque_limit" source="slide" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]0;0;0;1;1;1" epsilon="2" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlMode name="grasp">
		<ControlSet type="NakamuraControlSet" name="grasp_set" js_kd="[7,1]2;4;2;0.8;0.2;0.2;0.02" js_kp="[7,1]300;200;150;20;10;10;10">
			<Controller type="SoftHandController" name="close_hand" goal="[6,2]1,0;1,0;1,0;1,0;1,0;1,0" goal_is_relative="1" kp="[0,0]" kv="[0,0]" completion_times="[0,0]" v_max="[0,0]" a_max="[0,0]" reinterpolation="0" priority="0" role="hand_close" valve_times="[6,2]0,2;0,2;0,2;0,2;0,2;0,2" />
			<Controller type="InterpolatedHTransformController" name="rotate_wrist" goal="[4,4]0.9659258262890683,0,0.25881904510252074,0;0,1,0,0;-0.25881904510252074,0,0.9659258262890683,0;0,0,0,1" goal_is_relative="1" kp="[6,1]0;0;0;0;0;0" kv="[6,1]10;10;10;10;10;10" completion_times="[0,0]" v_max="[2,1]0;0.5" a_max="[0,0]" reinterpolation="0" priority="1" interpolation_type="cubic" operational_frame="EE" reference_frame="EE" role="wrist_rotation" />
		</ControlSet>
	</ControlMode>
	<ControlSwitch name="hand_closed" source="grasp" target="lift">
		<JumpCondition goal="[1,1]2" jump_criterion="5" epsilon="0" goal_is_relative="1" negate="0">
			<Sensor type="ClockSensor" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="grasp_joint_speed_limit" source="grasp" target="safety_stop">
		<JumpCondition goal="[7,1]0;0;0;0;0;0;0" jump_criterion="2" norm_weights="[7,1]0.333333;0.333333;0.333333;0.333333;0.333333;0.333333;0.25" epsilon="1" goal_is_relative="0" negate="1">
			<Sensor type="JointVelocitySensor" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="grasp_force_limit" source="grasp" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]1;1;1;0;0;0" epsilon="35" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="grasp_torque_limit" source="grasp" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]0;0;0;1;1;1" epsilon="2" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlMode name="lift">
		<ControlSet type="NakamuraControlSet" name="lift_set" js_kd="[7,1]2;4;2;0.8;0.2;0.2;0.02" js_kp="[7,1]300;200;150;20;10;10;10">
			<Controller type="InterpolatedHTransformController" name="lift_up" goal="[4,4]1,0,0,0.0003700178105597977;0,1,0,-7.172466181570259e-05;0,0,1,0.14999952647389508;0,0,0,1" goal_is_relative="1" kp="[6,1]0;0;0;0;0;0" kv="[6,1]10;10;10;10;10;10" completion_times="[0,0]" v_max="[2,1]0.1;0.5" a_max="[0,0]" reinterpolation="0" priority="1" interpolation_type="linear" operational_frame="EE" reference_frame="world" role="guarded_move" />
		</ControlSet>
	</ControlMode>
	<ControlSwitch name="lifted" source="lift" target="finished">
		<JumpCondition controller="lift_up" jump_criterion="4" norm_weights="[2,1]0.1;1" epsilon="0.005" goal_is_relative="1" negate="0">
			<Sensor type="FramePoseSensor" frame_id="EE" reference_frame="world" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="lift_joint_speed_limit" source="lift" target="safety_stop">
		<JumpCondition goal="[7,1]0;0;0;0;0;0;0" jump_criterion="2" norm_weights="[7,1]0.333333;0.333333;0.333333;0.333333;0.333333;0.333333;0.25" epsilon="1" goal_is_relative="0" negate="1">
			<Sensor type="JointVelocitySensor" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="lift_force_limit" source="lift" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]1;1;1;0;0;0" epsilon="35" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="lift_torque_limit" source="lift" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]0;0;0;1;1;1" epsilon="2" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlMode name="finished">
		<ControlSet type="NakamuraControlSet" name="finished_set" js_kd="[7,1]2;4;2;0.8;0.2;0.2;0.02" js_kp="[7,1]300;200;150;20;10;10;10">
			<Controller type="InterpolatedJointController" name="hold_pose" goal="[7,1]0;0;0;0;0;0;0" goal_is_relative="1" kp="[7,1]300;200;150;20;10;10;10" kv="[7,1]2;4;2;0.8;0.2;0.2;0.02" completion_times="[0,0]" v_max="[7,1]0.2;0.2;0.2;0.2;0.2;0.2;0.2" a_max="[0,0]" reinterpolation="0" priority="0" interpolation_type="cubic" role="hold" />
		</ControlSet>
	</ControlMode>
	<ControlSwitch name="finished_joint_speed_limit" source="finished" target="safety_stop">
		<JumpCondition goal="[7,1]0;0;0;0;0;0;0" jump_criterion="2" norm_weights="[7,1]0.333333;0.333333;0.333333;0.333333;0.333333;0.333333;0.25" epsilon="1" goal_is_relative="0" negate="1">
			<Sensor type="JointVelocitySensor" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="finished_force_limit" source="finished" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]1;1;1;0;0;0" epsilon="35" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlSwitch name="finished_torque_limit" source="finished" target="safety_stop">
		<JumpCondition goal="[6,1]0;0;0;0;0;0" jump_criterion="0" norm_weights="[6,1]0;0;0;1;1;1" epsilon="2" goal_is_relative="0" negate="1">
			<Sensor type="ForceTorqueSensor" port="0" frame="[4,4]1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1" frame_id="EE" />
		</JumpCondition>
	</ControlSwitch>
	<ControlMode name="safety_stop">
		<ControlSet type="NakamuraControlSet" name="safety_stop_set" js_kd="[7,1]2;4;2;0.8;0.2;0.2;0.02" js_kp="[7,1]300;200;150;20;10;10;10" role="safety">
			<Controller type="InterpolatedJointController" name="stop" goal="[7,1]0;0;0;0;0;0;0" goal_is_relative="1" kp="[7,1]300;200;150;20;10;10;10" kv="[7,1]2;4;2;0.8;0.2;0.2;0.02" completion_times="[0,0]" v_max="[7,1]0.2;0.2;0.2;0.2;0.2;0.2;0.2" a_max="[0,0]" reinterpolation="0" priority="0" interpolation_type="cubic" role="hold" />
		</ControlSet>
	</ControlMode>
</HybridAutomaton>
