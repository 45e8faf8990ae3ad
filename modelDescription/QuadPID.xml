<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="QuadPID" guid="{b5348ebb-c7a9-0feb-4e97-1ec427fb4f30}" description="Cascaded PID quadrotor controller (position -&gt; attitude -&gt; body rate -&gt; mixer) with two gain presets (tuned, the default; paper 000&apos;s Table 1 gains in this cascade), an inner rate loop, anti-windup and output saturation. Shares the project&apos;s common controller interface." version="0.1.0" generationTool="fmi2-cs 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0" license="MIT OR Apache-2.0">
  <CoSimulation modelIdentifier="QuadPID" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="1/s3"><BaseUnit s="-3"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Model events: fault injection, touch-down, crash, presets"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusError" description="Calls that return fmi2Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal (caught panics)"/>
    <Category name="logCalls" description="Every FMI function call (verbose)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="20.0" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="position_ref[1]" valueReference="0" description="Position reference, world frame (z up)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="position_ref[2]" valueReference="1" description="Position reference, world frame (z up)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="position_ref[3]" valueReference="2" description="Position reference, world frame (z up)" causality="input" variability="continuous">
      <Real unit="m" start="1.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="yaw_ref" valueReference="3" description="Yaw (heading) reference; positive turns the nose left (counter-clockwise seen from above)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="position_measured[1]" valueReference="4" description="Measured position, world frame (z up): connect to the plant&apos;s position_measured" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="position_measured[2]" valueReference="5" description="Measured position, world frame (z up): connect to the plant&apos;s position_measured" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="position_measured[3]" valueReference="6" description="Measured position, world frame (z up): connect to the plant&apos;s position_measured" causality="input" variability="continuous">
      <Real unit="m" start="1.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="velocity_measured[1]" valueReference="7" description="Measured velocity, world frame: connect to the plant&apos;s velocity_measured" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="velocity_measured[2]" valueReference="8" description="Measured velocity, world frame: connect to the plant&apos;s velocity_measured" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="velocity_measured[3]" valueReference="9" description="Measured velocity, world frame: connect to the plant&apos;s velocity_measured" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="attitude_measured[1]" valueReference="10" description="Measured roll, pitch, yaw (ZYX, z up; positive pitch nose down): connect to the plant&apos;s attitude_measured" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="attitude_measured[2]" valueReference="11" description="Measured roll, pitch, yaw (ZYX, z up; positive pitch nose down): connect to the plant&apos;s attitude_measured" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="attitude_measured[3]" valueReference="12" description="Measured roll, pitch, yaw (ZYX, z up; positive pitch nose down): connect to the plant&apos;s attitude_measured" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="gyro[1]" valueReference="13" description="Gyro reading (body rates p, q, r): connect to the plant&apos;s gyro" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="gyro[2]" valueReference="14" description="Gyro reading (body rates p, q, r): connect to the plant&apos;s gyro" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="gyro[3]" valueReference="15" description="Gyro reading (body rates p, q, r): connect to the plant&apos;s gyro" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="accelerometer[1]" valueReference="16" description="Specific force, body frame: connect to the plant&apos;s accelerometer (unused by the PID, part of the common interface)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="accelerometer[2]" valueReference="17" description="Specific force, body frame: connect to the plant&apos;s accelerometer (unused by the PID, part of the common interface)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="accelerometer[3]" valueReference="18" description="Specific force, body frame: connect to the plant&apos;s accelerometer (unused by the PID, part of the common interface)" causality="input" variability="continuous">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="motor_cmd[1]" valueReference="19" description="Normalized motor commands in [0, 1] (plus layout: 1 front, 2 right, 3 rear, 4 left): connect to the plant&apos;s motor_cmd" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="motor_cmd[2]" valueReference="20" description="Normalized motor commands in [0, 1] (plus layout: 1 front, 2 right, 3 rear, 4 left): connect to the plant&apos;s motor_cmd" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="motor_cmd[3]" valueReference="21" description="Normalized motor commands in [0, 1] (plus layout: 1 front, 2 right, 3 rear, 4 left): connect to the plant&apos;s motor_cmd" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="motor_cmd[4]" valueReference="22" description="Normalized motor commands in [0, 1] (plus layout: 1 front, 2 right, 3 rear, 4 left): connect to the plant&apos;s motor_cmd" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="thrust_cmd" valueReference="23" description="Total thrust the controller demands" causality="output" variability="discrete">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="torque_cmd[1]" valueReference="24" description="Body torque the controller demands (x forward, y left, z up)" causality="output" variability="discrete">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="torque_cmd[2]" valueReference="25" description="Body torque the controller demands (x forward, y left, z up)" causality="output" variability="discrete">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="torque_cmd[3]" valueReference="26" description="Body torque the controller demands (x forward, y left, z up)" causality="output" variability="discrete">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="attitude_ref[1]" valueReference="27" description="Roll and pitch references from the position loop, and yaw_ref" causality="output" variability="discrete">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="attitude_ref[2]" valueReference="28" description="Roll and pitch references from the position loop, and yaw_ref" causality="output" variability="discrete">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="attitude_ref[3]" valueReference="29" description="Roll and pitch references from the position loop, and yaw_ref" causality="output" variability="discrete">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="mixer_saturated" valueReference="30" description="A rotor command hit 0 or 1 (yaw authority was reduced first)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="sample_period" valueReference="31" description="Controller sample period. Updates happen at start_time + k*sample_period inside each fmi2DoStep; outputs hold between updates; any communication step size works" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0001" max="1.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="max_samples_per_step" valueReference="32" description="Largest number of controller updates (sample instants) one fmi2DoStep may run; a longer communication step is refused with an error instead of hanging the host (a 1e6 s step at 5 ms would be 2e8 updates)" causality="parameter" variability="fixed">
      <Integer min="1" max="1000000000" start="1000000"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="mass" valueReference="33" description="Assumed vehicle mass" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.001" max="10000.0" start="1.776"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="gravity" valueReference="34" description="Assumed gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0.0" max="100.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="inertia[1]" valueReference="35" description="Assumed principal moments of inertia" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-6" max="10000.0" start="0.0296"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="inertia[2]" valueReference="36" description="Assumed principal moments of inertia" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-6" max="10000.0" start="0.0296"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="inertia[3]" valueReference="37" description="Assumed principal moments of inertia" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-6" max="10000.0" start="0.0566"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="arm_length" valueReference="38" description="Assumed arm length" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="100.0" start="0.3"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="max_rotor_thrust" valueReference="39" description="Assumed thrust of one rotor at motor_cmd = 1" causality="parameter" variability="fixed">
      <Real unit="N" min="0.001" max="1000000.0" start="9.5"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="thrust_curve_quadratic" valueReference="40" description="Assumed thrust curve shape a (thrust = max*((1-a) cmd + a cmd^2)); the mixer inverts it" causality="parameter" variability="fixed">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="yaw_moment_coefficient" valueReference="41" description="Assumed reaction torque per newton of thrust" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-6" max="10.0" start="0.016"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="rotor_layout" valueReference="42" description="Assumed layout: 1 = plus, 2 = X (as the plant)" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="gyro_fdi" valueReference="43" description="Gyro fault detection and isolation from attitude redundancy: 1 = on (an axis whose reading stops following the rate implied by attitude_measured is declared failed, latched, and its rate comes from the attitude), 2 = on and the healthy axes&apos; bias and drift estimated against the attitude and removed (gyro_bias_estimate; for laws with no bias estimate of their own), 0 = off (the gyro is used as it reads)" causality="parameter" variability="fixed">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="gyro_fdi_excitation" valueReference="44" description="Gyro FDI: RMS of the high-passed attitude-derived rate above which an axis&apos;s reading is judged (below it the motion is too small to tell a dead axis from a still vehicle)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.001" max="100.0" start="0.15"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="gyro_fdi_scale_threshold" valueReference="45" description="Gyro FDI: an axis whose reading follows less than this share of the motion (scale K_h, paper 001) is declared failed" causality="parameter" variability="fixed">
      <Real min="0.0" max="0.99" start="0.3"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="gyro_fdi_confirm_time" valueReference="46" description="Gyro FDI: how long the failure condition must hold before the axis is declared failed" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="10.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="gyro_fdi_attitude_std" valueReference="47" description="Gyro FDI: attitude_measured noise its attitude filter assumes" causality="parameter" variability="fixed">
      <Real unit="rad" min="1e-5" max="1.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="gyro_fdi_accel_noise" valueReference="48" description="Gyro FDI: angular acceleration its attitude filter leaves to the measurement (process noise; larger follows faster, noisier)" causality="parameter" variability="fixed">
      <Real unit="rad/s2" min="0.001" max="10000.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="gyro_fdi_bias_time_constant" valueReference="49" description="Gyro FDI with gyro_fdi = 2: time constant of the bias estimate (gyro minus the attitude-derived rate, low-passed)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.05" max="1000.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="gyro_fdi_bias_estimate[1]" valueReference="50" description="Gyro FDI: estimated bias of each healthy axis (gyro minus the attitude-derived rate), removed from the rates the law receives with gyro_fdi = 2" causality="output" variability="discrete">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="gyro_fdi_bias_estimate[2]" valueReference="51" description="Gyro FDI: estimated bias of each healthy axis (gyro minus the attitude-derived rate), removed from the rates the law receives with gyro_fdi = 2" causality="output" variability="discrete">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="gyro_fdi_bias_estimate[3]" valueReference="52" description="Gyro FDI: estimated bias of each healthy axis (gyro minus the attitude-derived rate), removed from the rates the law receives with gyro_fdi = 2" causality="output" variability="discrete">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="gyro_fault_detected[1]" valueReference="53" description="Gyro FDI: axis (p, q, r) declared failed (latched)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="gyro_fault_detected[2]" valueReference="54" description="Gyro FDI: axis (p, q, r) declared failed (latched)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="gyro_fault_detected[3]" valueReference="55" description="Gyro FDI: axis (p, q, r) declared failed (latched)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="gyro_fault_time" valueReference="56" description="Gyro FDI: time of the first axis declared failed; -1 while none is" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="gyro_rate_estimate[1]" valueReference="57" description="Gyro FDI: the body rates the control law receives: the gyro, with each failed axis replaced by the rate implied by the attitude" causality="output" variability="discrete">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="gyro_rate_estimate[2]" valueReference="58" description="Gyro FDI: the body rates the control law receives: the gyro, with each failed axis replaced by the rate implied by the attitude" causality="output" variability="discrete">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="gyro_rate_estimate[3]" valueReference="59" description="Gyro FDI: the body rates the control law receives: the gyro, with each failed axis replaced by the rate implied by the attitude" causality="output" variability="discrete">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="gyro_scale_estimate[1]" valueReference="60" description="Gyro FDI: estimated scale of each gyro axis against the attitude-derived rate (1 healthy, 0 dead)" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="gyro_scale_estimate[2]" valueReference="61" description="Gyro FDI: estimated scale of each gyro axis against the attitude-derived rate (1 healthy, 0 dead)" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="gyro_scale_estimate[3]" valueReference="62" description="Gyro FDI: estimated scale of each gyro axis against the attitude-derived rate (1 healthy, 0 dead)" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="gain_preset" valueReference="63" description="Gain preset; sets the defaults of every gain, velocity weight and limit below (those set explicitly keep their value). 1 = tuned (the default): altitude Kp 6.25, Ki 10, Kd 6.1, velocity weight 0.72 s; position Kp 3.24, Ki 3.24, Kd 4.24, velocity weight 1 s; roll/pitch Kp 10, Ki 4; integral_limit 0.5 (1 m altitude and x steps: &lt; 1 % overshoot, inside 5 cm within 2.3 s, no slow integral tail). 2 = paper 000&apos;s Table 1 gains inside this cascade, not the paper&apos;s controller as printed (the altitude PID outputs a vertical acceleration, the roll/pitch PI a rate reference for the added rate loop; position and yaw gains and the limits are this project&apos;s): altitude Kp 1.5, Ki 1, Kd 1.8 (zeta ~ 0.31); roll/pitch Kp 10, Ki 0.05; position Kp 2.25, Ki 0.05, Kd 2.4; velocity weights 0; integral_limit 2. Both: rate_kp 25, yaw_kp 3, yaw_rate_kp 8, max_tilt 0.5 rad, max_tilt_rate 4 rad/s, max_yaw_rate 2 rad/s, max_vertical_accel 5 m/s2" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="position_kp" valueReference="64" description="Horizontal position loop P gain (acceleration per metre)" causality="parameter" variability="fixed">
      <Real unit="1/s2" min="0.0" max="10000.0" start="3.24"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="position_ki" valueReference="65" description="Horizontal position loop I gain" causality="parameter" variability="fixed">
      <Real unit="1/s3" min="0.0" max="10000.0" start="3.24"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="position_kd" valueReference="66" description="Horizontal position loop D gain (on measured velocity)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" max="10000.0" start="4.24"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="position_i_velocity_weight" valueReference="67" description="w: the horizontal integrators integrate (error - w * velocity) instead of the error; 0 = plain PID (Table 1). With w &gt; 0 the integral holds only disturbance compensation and returns to 0 after a reference step, so a step has no slow integral tail (an outer P loop of gain 1/w on a velocity PI)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="10.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="altitude_kp" valueReference="68" description="Altitude P gain (gain_preset 2, paper 000 Table 1: 1.5); output is vertical acceleration" causality="parameter" variability="fixed">
      <Real unit="1/s2" min="0.0" max="10000.0" start="6.25"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="altitude_ki" valueReference="69" description="Altitude I gain (gain_preset 2, paper 000 Table 1: 1)" causality="parameter" variability="fixed">
      <Real unit="1/s3" min="0.0" max="10000.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="altitude_kd" valueReference="70" description="Altitude D gain on measured vertical velocity (gain_preset 2, paper 000 Table 1: 1.8)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" max="10000.0" start="6.1"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="altitude_i_velocity_weight" valueReference="71" description="w: the altitude integrator integrates (error - w * vertical velocity) instead of the error; 0 = plain PID (Table 1), see position_i_velocity_weight" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="10.0" start="0.72"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="tilt_kp" valueReference="72" description="Roll/pitch angle P gain (gain_preset 2, paper 000 Table 1: 10); output is a body-rate reference" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" max="10000.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="tilt_ki" valueReference="73" description="Roll/pitch angle I gain (gain_preset 2, paper 000 Table 1: 0.05)" causality="parameter" variability="fixed">
      <Real unit="1/s2" min="0.0" max="10000.0" start="4.0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="tilt_kd" valueReference="74" description="Roll/pitch angle D gain on the measured body rate (rate reference per rad/s; paper 000 Table 1: 0, both presets); e.g. 0.15 flies the fuzzy PID&apos;s hover Kd" causality="parameter" variability="fixed">
      <Real min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="yaw_kp" valueReference="75" description="Yaw angle P gain (rate reference per radian)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" max="10000.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="rate_kp" valueReference="76" description="Roll/pitch inner rate loop gain (angular acceleration per rad/s of rate error); added because Table 1&apos;s Kd = 0 leaves the rigid body undamped" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" max="10000.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="yaw_rate_kp" valueReference="77" description="Yaw rate loop gain" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" max="10000.0" start="8.0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="max_tilt" valueReference="78" description="Limit on the roll and pitch references" causality="parameter" variability="fixed">
      <Real unit="rad" min="0.0" max="1.4" start="0.5"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="max_tilt_rate" valueReference="79" description="Limit on the roll/pitch rate references" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" max="100.0" start="4.0"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="max_yaw_rate" valueReference="80" description="Limit on the yaw rate reference" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" max="100.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="max_vertical_accel" valueReference="81" description="Limit on the vertical acceleration command" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0.0" max="1000.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="integral_limit" valueReference="82" description="Anti-windup clamp on every integrator state (m s for position loops, rad s for angle loops)" causality="parameter" variability="fixed">
      <Real min="0.0" max="1000.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="reference_feedforward" valueReference="83" description="Scale of the position loop&apos;s reference velocity and acceleration feed-forward (from a critically damped filter on position_ref, gated off for references the vehicle cannot follow): 0 = plain PID position loop (the default of the papers&apos; PID-based controllers), 1 = full (QuadAdaptiveFuzzy&apos;s own loop and QuadFaultTolerant&apos;s default)" causality="parameter" variability="fixed">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="reference_bandwidth" valueReference="84" description="Bandwidth of the critically damped second-order filter that differentiates position_ref for the feed-forward (capped at 0.5/sample_period)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.1" max="1000.0" start="20.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
