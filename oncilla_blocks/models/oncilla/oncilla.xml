<!--
  Oncilla-like quadruped (EPFL Oncilla, as simulated in Ferreira 2014). One robot file; scenes
  include it. See README.md beside this file for which numbers are sourced and which estimated.
  Conventions: forward is +x, left is +y, up is +z. Hip swing positive = leg forward; knee
  positive = flexion (leg shorter); the hip "encoder" reads the leg-axis angle (hip joint
  minus half the knee angle), measured from trunk vertical.
-->
<mujoco model="oncilla">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast"/>

  <default>
    <geom contype="1" conaffinity="1" friction="0.9 0.01 0.001" solref="0.004 1"/>
    <site group="4"/>
    <default class="flap">
      <!-- hip flap (roll): held at 0 by a stiff servo, as in the thesis -->
      <joint axis="1 0 0" range="-15 15" damping="0.5" armature="0.002"/>
      <!-- ctrlrange is in radians: the compiler does not convert it --><position kp="50" kv="0.5" forcerange="-8 8" ctrlrange="-0.2618 0.2618"/>
    </default>
    <default class="hip">
      <!-- axis -y: positive swings the foot forward (+x) -->
      <joint axis="0 -1 0" range="-70 90" damping="0.05" armature="0.002"/>
      <!-- estimated: a hobby-servo class drive for a 5 kg robot, 8 N m peak -->
      <position kp="47" kv="1.2" forcerange="-8 8" ctrlrange="-1.0472 1.0472"/>
    </default>
    <default class="knee">
      <!-- axis +y: positive flexes, the shank folding back; the stop at 65 deg is the
           pantograph's extension stop, where the spring's preload holds the leg -->
      <joint axis="0 1 0" range="65 150" damping="0.02" armature="0.002"/>
      <!-- the retraction cable: it can only pull the leg shorter (force >= 0) -->
      <position kp="46" forcerange="0 6" ctrlrange="0.9599 2.618"/>
    </default>
    <default class="pantograph">
      <!-- the passive leg spring on hip-to-foot length: 460 N/m, 10 N preload at the stop
           (rest length 0.1687 m + 10/460 m), strongly damped. The plant block sets
           stiffness and preload from its parameters. -->
      <tendon stiffness="460" springlength="0.1904" damping="60" limited="false"/>
    </default>
    <default class="hipgeom">
      <geom type="cylinder" size="0.02 0.015" euler="90 0 0" mass="0.03" contype="0"
            conaffinity="0" rgba="0.3 0.3 0.3 1"/>
    </default>
    <default class="thigh">
      <geom type="capsule" fromto="0 0 0 0 0 -0.1" size="0.011" mass="0.17" contype="0"
            conaffinity="0" rgba="0.85 0.55 0.15 1"/>
    </default>
    <default class="shank">
      <geom type="capsule" fromto="0 0 0 0 0 -0.085" size="0.008" mass="0.10" contype="0"
            conaffinity="0" rgba="0.85 0.55 0.15 1"/>
    </default>
    <default class="dorsum">
      <!-- the dorsum paw: a strip ahead of the lower shank that meets an obstacle's face
           before the foot pad does -->
      <geom type="capsule" fromto="0.016 0 -0.052 0.016 0 -0.088" size="0.006" mass="0.02"
            rgba="0.2 0.5 0.9 1"/>
      <site type="box" pos="0.018 0 -0.07" size="0.012 0.012 0.026"/>
    </default>
    <default class="foot">
      <geom type="sphere" pos="0 0 -0.1" size="0.015" mass="0.03" rgba="0.1 0.1 0.1 1"/>
    </default>
    <default class="footpad">
      <site type="sphere" pos="0 0 -0.1" size="0.0165"/>
    </default>
    <default class="marker">
      <site type="sphere" size="0.005"/>
    </default>
  </default>

  <worldbody>
    <body name="trunk" pos="0 0 0.2">
      <freejoint name="root"/>
      <!-- 3.7 kg box (estimated proportions of the Oncilla body; 5.1 kg total is sourced) -->
      <geom name="trunk" type="box" size="0.2 0.07 0.045" mass="3.7" rgba="0.25 0.3 0.35 1"/>
      <site name="trunk_skin" type="box" size="0.202 0.072 0.047"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <camera name="side" pos="0 -1.1 0.15" xyaxes="1 0 0 0 0.2 1" mode="track"/>
      <body name="hip_FL" pos="0.18 0.085 0">
        <joint name="flap_FL" class="flap"/>
        <geom class="hipgeom"/>
        <body name="thigh_FL">
          <joint name="hip_FL" class="hip"/>
          <site name="hip_FL" class="marker"/>
          <geom class="thigh"/>
          <body name="shank_FL" pos="0 0 -0.1">
            <joint name="knee_FL" class="knee"/>
            <geom class="shank"/>
            <geom name="dorsum_FL" class="dorsum"/>
            <site name="dorsum_FL" class="dorsum"/>
            <geom name="foot_FL" class="foot"/>
            <site name="foot_FL" class="footpad"/>
          </body>
        </body>
      </body>
      <body name="hip_FR" pos="0.18 -0.085 0">
        <joint name="flap_FR" class="flap"/>
        <geom class="hipgeom"/>
        <body name="thigh_FR">
          <joint name="hip_FR" class="hip"/>
          <site name="hip_FR" class="marker"/>
          <geom class="thigh"/>
          <body name="shank_FR" pos="0 0 -0.1">
            <joint name="knee_FR" class="knee"/>
            <geom class="shank"/>
            <geom name="dorsum_FR" class="dorsum"/>
            <site name="dorsum_FR" class="dorsum"/>
            <geom name="foot_FR" class="foot"/>
            <site name="foot_FR" class="footpad"/>
          </body>
        </body>
      </body>
      <body name="hip_HL" pos="-0.18 0.085 0">
        <joint name="flap_HL" class="flap"/>
        <geom class="hipgeom"/>
        <body name="thigh_HL">
          <joint name="hip_HL" class="hip"/>
          <site name="hip_HL" class="marker"/>
          <geom class="thigh"/>
          <body name="shank_HL" pos="0 0 -0.1">
            <joint name="knee_HL" class="knee"/>
            <geom class="shank"/>
            <geom name="dorsum_HL" class="dorsum"/>
            <site name="dorsum_HL" class="dorsum"/>
            <geom name="foot_HL" class="foot"/>
            <site name="foot_HL" class="footpad"/>
          </body>
        </body>
      </body>
      <body name="hip_HR" pos="-0.18 -0.085 0">
        <joint name="flap_HR" class="flap"/>
        <geom class="hipgeom"/>
        <body name="thigh_HR">
          <joint name="hip_HR" class="hip"/>
          <site name="hip_HR" class="marker"/>
          <geom class="thigh"/>
          <body name="shank_HR" pos="0 0 -0.1">
            <joint name="knee_HR" class="knee"/>
            <geom class="shank"/>
            <geom name="dorsum_HR" class="dorsum"/>
            <site name="dorsum_HR" class="dorsum"/>
            <geom name="foot_HR" class="foot"/>
            <site name="foot_HR" class="footpad"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="leg_axis_FL">
      <joint joint="hip_FL" coef="1"/>
      <joint joint="knee_FL" coef="-0.5"/>
    </fixed>
    <spatial name="pantograph_FL" class="pantograph">
      <site site="hip_FL"/>
      <site site="foot_FL"/>
    </spatial>
    <fixed name="leg_axis_FR">
      <joint joint="hip_FR" coef="1"/>
      <joint joint="knee_FR" coef="-0.5"/>
    </fixed>
    <spatial name="pantograph_FR" class="pantograph">
      <site site="hip_FR"/>
      <site site="foot_FR"/>
    </spatial>
    <fixed name="leg_axis_HL">
      <joint joint="hip_HL" coef="1"/>
      <joint joint="knee_HL" coef="-0.5"/>
    </fixed>
    <spatial name="pantograph_HL" class="pantograph">
      <site site="hip_HL"/>
      <site site="foot_HL"/>
    </spatial>
    <fixed name="leg_axis_HR">
      <joint joint="hip_HR" coef="1"/>
      <joint joint="knee_HR" coef="-0.5"/>
    </fixed>
    <spatial name="pantograph_HR" class="pantograph">
      <site site="hip_HR"/>
      <site site="foot_HR"/>
    </spatial>
  </tendon>

  <actuator>
    <position name="hip_FL" class="hip" tendon="leg_axis_FL"/>
    <position name="knee_FL" class="knee" joint="knee_FL"/>
    <position name="flap_FL" class="flap" joint="flap_FL"/>
    <position name="hip_FR" class="hip" tendon="leg_axis_FR"/>
    <position name="knee_FR" class="knee" joint="knee_FR"/>
    <position name="flap_FR" class="flap" joint="flap_FR"/>
    <position name="hip_HL" class="hip" tendon="leg_axis_HL"/>
    <position name="knee_HL" class="knee" joint="knee_HL"/>
    <position name="flap_HL" class="flap" joint="flap_HL"/>
    <position name="hip_HR" class="hip" tendon="leg_axis_HR"/>
    <position name="knee_HR" class="knee" joint="knee_HR"/>
    <position name="flap_HR" class="flap" joint="flap_HR"/>
  </actuator>

  <sensor>
    <touch name="foot_FL" site="foot_FL"/>
    <touch name="foot_FR" site="foot_FR"/>
    <touch name="foot_HL" site="foot_HL"/>
    <touch name="foot_HR" site="foot_HR"/>
    <touch name="dorsum_FL" site="dorsum_FL"/>
    <touch name="dorsum_FR" site="dorsum_FR"/>
    <touch name="dorsum_HL" site="dorsum_HL"/>
    <touch name="dorsum_HR" site="dorsum_HR"/>
    <tendonpos name="hip_FL" tendon="leg_axis_FL"/>
    <tendonpos name="hip_FR" tendon="leg_axis_FR"/>
    <tendonpos name="hip_HL" tendon="leg_axis_HL"/>
    <tendonpos name="hip_HR" tendon="leg_axis_HR"/>
    <jointpos name="knee_FL" joint="knee_FL"/>
    <jointpos name="knee_FR" joint="knee_FR"/>
    <jointpos name="knee_HL" joint="knee_HL"/>
    <jointpos name="knee_HR" joint="knee_HR"/>
    <accelerometer name="acc" site="imu"/>
    <gyro name="gyro" site="imu"/>
    <framepos name="trunk_pos" objtype="body" objname="trunk"/>
    <framelinvel name="trunk_vel" objtype="body" objname="trunk"/>
    <touch name="trunk_touch" site="trunk_skin"/>
  </sensor>
</mujoco>
