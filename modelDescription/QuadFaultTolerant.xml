<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="QuadFaultTolerant" guid="{b5b95509-544a-5637-6ccb-131c60cb5a98}" description="Fault-tolerant quadrotor controller: the cascaded PID in healthy flight; after the complete loss of any one rotor (told through rotor_health, or detected and isolated from the measurements), or of two opposite rotors (told), it gives up yaw and controls the thrust direction while spinning (reduced-attitude dynamic inversion with the full rigid-body model, allocation over the three remaining rotors; Mueller &amp; D&apos;Andrea, ICRA 2014 and IJRR 2016; Sun, Wang, Chu &amp; de Visser, IEEE T-RO 2021), holds position and lands on command. A second rotor fault is estimated jointly with the first and every rotor flown on its estimate (flight_mode: four, three, two opposite rotors, emergency landing); a gyro failure is not taken for a rotor loss. Shares the project&apos;s common controller interface." version="0.1.0" generationTool="fmi2-cs 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0" license="MIT OR Apache-2.0">
  <CoSimulation modelIdentifier="QuadFaultTolerant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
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
      <Integer min="0" max="2" start="2"/>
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
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="reference_bandwidth" valueReference="84" description="Bandwidth of the critically damped second-order filter that differentiates position_ref for the feed-forward (capped at 0.5/sample_period)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.1" max="1000.0" start="20.0"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="rotor_health[1]" valueReference="85" description="Effectiveness of each rotor as the plant applies it (connect to the plant&apos;s rotor_health: ground truth); used only with fault_information = 1" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="rotor_health[2]" valueReference="86" description="Effectiveness of each rotor as the plant applies it (connect to the plant&apos;s rotor_health: ground truth); used only with fault_information = 1" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="rotor_health[3]" valueReference="87" description="Effectiveness of each rotor as the plant applies it (connect to the plant&apos;s rotor_health: ground truth); used only with fault_information = 1" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="rotor_health[4]" valueReference="88" description="Effectiveness of each rotor as the plant applies it (connect to the plant&apos;s rotor_health: ground truth); used only with fault_information = 1" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="fault_information" valueReference="89" description="1 = told: use the rotor_health input; 0 = not told (the default): detect and isolate a lost rotor from the measurements (rotor_health_estimate)" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="loss_threshold" valueReference="90" description="Told: a rotor whose rotor_health is below this is treated as lost: commanded to 0, the three-rotor law takes over (latched). Above it the cascaded PID flies on, its command to that rotor divided by the effectiveness. Not told, the three-rotor law takes over when the detector declares a fault (detection_threshold), and a rotor below the four-rotor limit is still flown in its spin (at a share of its estimate) while its estimate stays above this" causality="parameter" variability="fixed">
      <Real min="0.0" max="1.0" start="0.35"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="four_rotor_margin" valueReference="91" description="Not told: after a rotor is declared faulty, the vehicle stays on four rotors (the cascaded PID, that rotor&apos;s command divided by its effectiveness estimate) while the estimate e keeps four-rotor hover feasible, e*max_rotor_thrust &gt;= (1 + four_rotor_margin) * the hover thrust per rotor (yaw still balanced); below that the three-rotor law takes over (latched). Larger: three-rotor flight sooner" causality="parameter" variability="fixed">
      <Real min="0.0" max="10.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="reflex_threshold" valueReference="92" description="Not told, before a fault is declared: when the detector&apos;s effectiveness estimate of a rotor is below this, its opposite rotor is capped at the thrust the failing one still makes (limits the pitch/roll rate built up while the detection is confirmed); 0 = off" causality="parameter" variability="fixed">
      <Real min="0.0" max="1.0" start="0.8"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="reflex_gain" valueReference="93" description="Not told, the reflex: the opposite rotor is capped at (1 - reflex_gain*(1 - e)) times its thrust, e the failing rotor&apos;s effectiveness estimate (1 = the thrust the failing rotor still makes; larger anticipates the rest of a loss still in the rotor lag)" causality="parameter" variability="fixed">
      <Real min="0.0" max="100.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="reflex_collective" valueReference="94" description="Not told, rotors small for the airframe only (as small_rotor_thrust_priority): while the reflex acts, the thrust the failing rotor no longer makes (1 - e times its command) and the thrust the reflex takes off its opposite rotor are put, this many times over and shared equally, on the two rotors next to it (the loss&apos;s lift at once, before the detection is confirmed; their yaw torque is the way the loss spins the body anyway). 0 = off (the law before)" causality="parameter" variability="fixed">
      <Real min="0.0" max="2.0" start="1.5"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="inner_loop" valueReference="95" description="Rotational inner loop, healthy flight and three-rotor law alike: 1 = model inversion (the default) (the torque from the full rigid-body model: inertia, Coriolis, rotor gyroscopic momentum, damping), 2 = incremental NDI (the torque increment that turns the measured angular acceleration into the desired one; needs only the inertia as control effectiveness; Smeur, Chu &amp; de Croon 2016, Sun, Wang, Chu &amp; de Visser 2021)" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="indi_filter_frequency" valueReference="96" description="INDI: natural frequency of the second-order filter on the gyro (its derivative is the measured angular acceleration) and, synchronized, on the rotor-model torque" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="1.0" max="1000.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="indi_filter_damping" valueReference="97" description="INDI: damping ratio of that filter" causality="parameter" variability="fixed">
      <Real min="0.1" max="2.0" start="0.55"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="ft_attitude_frequency" valueReference="98" description="Three-rotor law: natural frequency of the reduced-attitude (thrust-direction) loop" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.1" max="100.0" start="7.0"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="ft_attitude_damping" valueReference="99" description="Three-rotor law: damping ratio of the reduced-attitude loop" causality="parameter" variability="fixed">
      <Real min="0.05" max="5.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="ft_position_kp" valueReference="100" description="Three-rotor law: horizontal position P gain (acceleration per metre)" causality="parameter" variability="fixed">
      <Real unit="1/s2" min="0.0" max="100.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="ft_position_ki" valueReference="101" description="Three-rotor law: horizontal position I gain" causality="parameter" variability="fixed">
      <Real unit="1/s3" min="0.0" max="100.0" start="0.3"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="ft_position_kd" valueReference="102" description="Three-rotor law: horizontal velocity gain" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" max="100.0" start="2.5"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="ft_altitude_kp" valueReference="103" description="Three-rotor law: altitude P gain" causality="parameter" variability="fixed">
      <Real unit="1/s2" min="0.0" max="100.0" start="6.0"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="ft_altitude_ki" valueReference="104" description="Three-rotor law: altitude I gain" causality="parameter" variability="fixed">
      <Real unit="1/s3" min="0.0" max="100.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="ft_altitude_kd" valueReference="105" description="Three-rotor law: vertical velocity gain (also the descent-rate gain while landing)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" max="100.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="ft_max_tilt" valueReference="106" description="Three-rotor law: largest tilt of the desired thrust direction" causality="parameter" variability="fixed">
      <Real unit="rad" min="0.0" max="1.2" start="0.35"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="ft_max_vertical_accel" valueReference="107" description="Three-rotor law: limit on the vertical acceleration command" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0.0" max="50.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="ft_integral_limit" valueReference="108" description="Three-rotor law: clamp on the position and altitude integrators (m s)" causality="parameter" variability="fixed">
      <Real min="0.0" max="100.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="opposite_rotor_thrust" valueReference="109" description="Three-rotor law: thrust of the rotor opposite the lost one at the relaxed-hover equilibrium it steers to (its torque acts one way only; the bias makes it usable both ways). Used fully above 10 rad/s of spin, faded in from 5 rad/s" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" max="100.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="prediction_time" valueReference="110" description="Three-rotor law: the attitude is predicted this far ahead along the measured rate (sampling, input hold and rotor lag delay the torque while the body spins)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="0.1" start="0.0"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="lag_compensation" valueReference="111" description="Three-rotor law: fraction of the dead-beat inverse of the rotor lag added to the thrust commands (0 off, 1 dead-beat)" causality="parameter" variability="fixed">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="landing_speed" valueReference="112" description="Three-rotor law: with position_ref[3] &lt;= 0 the vehicle descends at this rate down to 1 m, slowing to 30 % of it at 0.3 m, and cuts the motors below 0.02 m (touch-down)" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0.05" max="3.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="position_fade_rate" valueReference="113" description="Three-rotor law: level first, then position. Below this spin rate the horizontal position loop&apos;s output is scaled by (|r|/position_fade_rate)^2 (while the spin builds up the thrust direction is barely controllable); 0 = full gain always" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" max="100.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="two_rotor_output_angle" valueReference="114" description="Two opposite rotors lost (told): the angle, from the remaining pair&apos;s single torque axis in the sense of the spin, of the one reduced-attitude output that axis controls, y = cos(chi) n_x + sin(chi) n_y (the output redefinition of Sun, Wang, Chu &amp; de Visser, IEEE T-RO 2021); the other combination is internal dynamics" causality="parameter" variability="fixed">
      <Real unit="rad" min="-3.15" max="3.15" start="0.95"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="coupling_steering" valueReference="115" description="Three-rotor law: while the rotor opposite the lost one would have to pull (its torque acts one way) and the rotors&apos; gyroscopic momentum still dominates the coupling (before the spin builds up), the rate about the remaining pair&apos;s torque axis is steered (at this gain) to the value whose gyroscopic coupling gives the wanted acceleration instead; takes out the rate the loss builds up during the command delay. 0 = off (the law without it)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" max="100.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="equilibrium_switch_share" valueReference="116" description="Three-rotor law: when the opposite_rotor_thrust equilibrium would ask a rotor next to the lost one for more than this share of the thrust it can make (max_rotor_thrust, or its estimate), the target is instead the relaxed hover with the largest margin on every rotor&apos;s limit (the feasibility oracle&apos;s equilibrium, Mueller &amp; D&apos;Andrea 2014/2016): small rotors fly the equilibrium that needs least of them. A weakened neighbour switches at 0.9 regardless; 10 = only then (the law before)" causality="parameter" variability="fixed">
      <Real min="0.0" max="10.0" start="0.9"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="small_rotor_thrust_priority" valueReference="117" description="Three-rotor law, rotors small for the airframe only (the single-loss bias equilibrium would ask a neighbour of the lost rotor more than equilibrium_switch_share of max_rotor_thrust): when the total thrust asked cannot be made with the torque asked, this share of the torque about the remaining pair&apos;s axis (the one that costs the pair&apos;s lift) is given up before the thrust is cut (altitude priority while the spin builds; the transient bound of crates/feasibility). 0 = torque first always (the law before)" causality="parameter" variability="fixed">
      <Real min="0.0" max="1.0" start="0.3"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="coupling_estimation" valueReference="118" description="Three-rotor law: 1 = estimate the roll/pitch rate coupling r (J_z - J_x) + h_r online (least squares on the measured angular acceleration, the assumed inertia and rotor inertia as the prior) and fly on the estimate; 0 = the assumed airframe&apos;s. With the yaw inertia or rotor_inertia off the assumption the model&apos;s coupling has the wrong size and, during the spin-up, the wrong sign" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="rotor_time_constant" valueReference="119" description="Assumed motor lag time constant (the plant&apos;s rotor_time_constant)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.001" max="1.0" start="0.02"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="rotational_damping[1]" valueReference="120" description="Assumed rotational damping per body axis (the plant&apos;s rotational_damping)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" max="10.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="rotational_damping[2]" valueReference="121" description="Assumed rotational damping per body axis (the plant&apos;s rotational_damping)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" max="10.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="rotational_damping[3]" valueReference="122" description="Assumed rotational damping per body axis (the plant&apos;s rotational_damping)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" max="10.0" start="0.014"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="rotor_inertia" valueReference="123" description="Assumed moment of inertia of one rotor (gyroscopic term)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" max="1.0" start="6e-5"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="max_rotor_speed" valueReference="124" description="Assumed rotor speed at max_rotor_thrust" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" max="100000.0" start="1000.0"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="detection_threshold" valueReference="125" description="Not told: a rotor is declared faulty (and the three-rotor law takes over without it) when its effectiveness estimate stays below this" causality="parameter" variability="fixed">
      <Real min="0.0" max="1.0" start="0.6"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="detection_persistence" valueReference="126" description="Not told: ... for this long" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="1.0" start="0.015"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="detection_filter" valueReference="127" description="Not told: time constant of the low-pass filter on the torque/thrust residual" causality="parameter" variability="fixed">
      <Real unit="s" min="0.001" max="1.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="detection_min_thrust" valueReference="128" description="Not told: rotors expected to make less thrust than this are not judged" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" max="100.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="detection_thrust_consistency" valueReference="129" description="Not told: a rotor is judged weakened (the reflex, the estimate, the declaration) only when the thrust residual (accelerometer z) shows at least this share of the thrust the torque/thrust fit says it lost (a rotor loss takes thrust; a failed gyro axis makes a torque residual without a thrust deficit); 0 = off" causality="parameter" variability="fixed">
      <Real min="0.0" max="1.0" start="0.3"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="rotor_health_estimate[1]" valueReference="130" description="Estimated effectiveness of each rotor from the torque/thrust residual (1 for rotors not isolated); latched once the isolated rotor is no longer driven" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="rotor_health_estimate[2]" valueReference="131" description="Estimated effectiveness of each rotor from the torque/thrust residual (1 for rotors not isolated); latched once the isolated rotor is no longer driven" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="rotor_health_estimate[3]" valueReference="132" description="Estimated effectiveness of each rotor from the torque/thrust residual (1 for rotors not isolated); latched once the isolated rotor is no longer driven" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="rotor_health_estimate[4]" valueReference="133" description="Estimated effectiveness of each rotor from the torque/thrust residual (1 for rotors not isolated); latched once the isolated rotor is no longer driven" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="detected_rotor" valueReference="134" description="Rotor declared faulty by the detector (1..4), 0 while none" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="detection_time" valueReference="135" description="Time since initialization at which the detector declared the fault (-1 before)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="lost_rotor" valueReference="136" description="Rotor the three-rotor law treats as lost (1..4; from rotor_health when told, from the detector when not), 0 while the cascaded PID flies and while the spinning law still flies a rotor weakened below the four-rotor limit (not told: commanded to a share of its estimated thrust, counted on in the allocation and the relaxed-hover equilibrium)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="flight_mode" valueReference="137" description="Mode the law flies: 0 four rotors (the cascaded PID, weakened rotors compensated), 1 spinning (three rotors, one lost; or, not told, four with one weakened below the four-rotor limit flown at a share of its estimate, lost_rotor 0), 2 two opposite rotors, 3 emergency landing (no steady state on what is left: a controlled descent to touch-down)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="residual[1]" valueReference="138" description="Filtered detection residual: roll and pitch torque residual divided by the arm length, and thrust residual (all in N)" causality="output" variability="discrete">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="residual[2]" valueReference="139" description="Filtered detection residual: roll and pitch torque residual divided by the arm length, and thrust residual (all in N)" causality="output" variability="discrete">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="residual[3]" valueReference="140" description="Filtered detection residual: roll and pitch torque residual divided by the arm length, and thrust residual (all in N)" causality="output" variability="discrete">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="thrust_direction_error" valueReference="141" description="Three-rotor law: distance of the desired thrust direction in body axes from the target spin axis (about the angle)" causality="output" variability="discrete">
      <Real unit="rad"/>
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
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies=""/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="140" dependencies=""/>
      <Unknown index="141" dependencies=""/>
      <Unknown index="142" dependencies=""/>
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
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
