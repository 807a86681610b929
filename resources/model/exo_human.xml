<!-- ExoBalance human-exoskeleton model (MuJoCo 2.2.2). Generated layout, hand-maintained.
  Frames: z up, x forward, y left. Segment lengths: DeepMimic humanoid3d (resources/gait/humanoid3d.txt,
  MIT), converted y-up -> z-up. Masses: paper Table 8, human + exoskeleton parts as separate geoms
  (human 74.25 kg + exoskeleton 21 kg = 95.25 kg; the table's stated total 96 kg is 0.8 % higher than
  the sum of its rows). Joint ranges: human range of motion (see docs in core/sim/README.md).
  Joint damping = the PD servo's kd (integrated implicitly by MuJoCo, stable for light segments);
  the kp part and the target-velocity feed-forward are computed by core/sim and applied through the
  motor actuators below (ctrl = torque, N m). Exo motors: hip_y and knee_y, 150 N m peak: core/sim
  limits their net torque (PD including damping) to the drive's peak and torque-speed line and
  commands that plus kd*qdot, which the implicit damping removes again; hence their ctrlrange
  (150 + kd * 9.5 rad/s) is emulation headroom, not the drive's limit. -->
<mujoco model="exobalance_human_exo">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.005" integrator="Euler" iterations="50"/>
  <size nconmax="200" njmax="800" nstack="300000"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
  </visual>
  <default>
    <joint type="hinge" limited="true" armature="0.02" damping="20" axis="1 0 0"/>
    <!-- body geoms collide with the floor only (contype 2 vs floor conaffinity 2); friction low so the
         floor's friction (the curriculum's parameter) governs the contact: MuJoCo takes the max -->
    <geom contype="2" conaffinity="1" friction="0.1 0.005 0.0001" rgba="0.85 0.7 0.6 1" condim="3"/>
    <motor ctrllimited="true"/>
    <site type="sphere" size="0.01" rgba="0 0.6 1 1" group="3"/>
    <default class="nocontact"><geom contype="0" conaffinity="0"/></default>
    <default class="exo"><geom contype="0" conaffinity="0" rgba="0.2 0.3 0.45 1"/></default>
    <default class="exo_inner"><geom contype="0" conaffinity="0" rgba="0.2 0.3 0.45 1" group="4"/></default>
    <default class="foot"><geom rgba="0.25 0.25 0.3 1"/></default>
    <default class="cell"><site type="box" size="0.03 0.028 0.012" rgba="0.9 0.1 0.1 0.5"/></default>
    <default class="chest"><joint damping="200" range="-0.6 0.6"/></default>
    <default class="neck"><joint damping="20" range="-0.8 0.8"/></default>
    <default class="shoulder"><joint damping="80"/></default>
    <default class="elbow"><joint damping="60" axis="0 1 0" range="-2.6 0"/></default>
    <default class="wrist"><joint damping="2" axis="0 1 0" range="-1.2 1.2"/></default>
    <default class="hip_x"><joint damping="100" range="-0.8 0.8"/></default>
    <default class="hip_z"><joint damping="100" axis="0 0 1" range="-0.8 0.8"/></default>
    <!-- exoskeleton drives: rotor inertia reflected through the gear adds armature -->
    <default class="exo_hip"><joint damping="100" axis="0 1 0" range="-2.1 0.6" armature="0.1"/></default>
    <default class="exo_knee"><joint damping="100" axis="0 1 0" range="-0.05 2.4" armature="0.1"/></default>
    <default class="ankle_x"><joint damping="80" range="-0.6 0.6"/></default>
    <default class="ankle_y"><joint damping="80" axis="0 1 0" range="-0.6 0.9"/></default>
    <default class="ankle_z"><joint damping="80" axis="0 0 1" range="-0.6 0.6"/></default>
  </default>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.85 0.87 0.9" rgb2="0.7 0.72 0.75" width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true" reflectance="0.1"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.9 0.93 0.97" rgb2="0.6 0.7 0.8" width="256" height="256"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 0 6" dir="0 0 -1" directional="true" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="grid" contype="1" conaffinity="2" friction="1 0.005 0.0001"/>
    <!-- pelvis (human 10.425 kg + exo frame 1 kg) and abdomen (12.25 kg) -->
    <body name="pelvis" pos="0 0 0.9">
      <freejoint name="root"/>
      <geom name="pelvis" type="sphere" pos="0 0 0.07" size="0.09" mass="10.425"/>
      <geom name="abdomen" type="capsule" fromto="0 -0.06 0.17 0 0.06 0.17" size="0.08" mass="12.25"/>
      <geom name="pelvis_frame" type="box" pos="-0.11 0 0.05" size="0.02 0.16 0.05" mass="1.0" class="exo"/>
      <site name="pelvis_imu" pos="0 0 0"/>
      <!-- chest 10.25 kg -->
      <body name="chest" pos="0 0 0.236151">
        <joint name="chest_x" class="chest"/>
        <joint name="chest_y" class="chest" axis="0 1 0"/>
        <joint name="chest_z" class="chest" axis="0 0 1"/>
        <geom name="chest" type="sphere" pos="0 0 0.12" size="0.11" mass="10.25"/>
        <!-- neck 2.475 kg, head 3.3 kg -->
        <body name="head" pos="0 0 0.223894">
          <joint name="neck_x" class="neck"/>
          <joint name="neck_y" class="neck" axis="0 1 0"/>
          <joint name="neck_z" class="neck" axis="0 0 1"/>
          <geom name="neck" type="capsule" fromto="0 0 0 0 0 0.07" size="0.04" mass="2.475" class="nocontact"/>
          <geom name="head" type="sphere" pos="0 0 0.175" size="0.1025" mass="3.3"/>
        </body>
        <!-- right arm: shoulder 1.5 kg (in the chest), upper arm 1.8, forearm 1.0125, hand 0.5625 -->
        <geom name="right_shoulder" type="sphere" pos="-0.02405 -0.18311 0.2435" size="0.05" mass="1.5" class="nocontact"/>
        <body name="right_upper_arm" pos="-0.02405 -0.18311 0.2435">
          <joint name="right_shoulder_x" class="shoulder" range="-3.14 0.5"/>
          <joint name="right_shoulder_y" class="shoulder" axis="0 1 0" range="-3.14 0.7"/>
          <joint name="right_shoulder_z" class="shoulder" axis="0 0 1" range="-1.5 1.5"/>
          <geom name="right_upper_arm" type="capsule" fromto="0 0 -0.05 0 0 -0.23" size="0.045" mass="1.8"/>
          <body name="right_forearm" pos="0 0 -0.274788">
            <joint name="right_elbow_y" class="elbow"/>
            <geom name="right_forearm" type="capsule" fromto="0 0 -0.05 0 0 -0.2" size="0.04" mass="1.0125"/>
            <body name="right_hand" pos="0 0 -0.258947">
              <joint name="right_wrist_y" class="wrist"/>
              <geom name="right_hand" type="sphere" size="0.04" mass="0.5625"/>
            </body>
          </body>
        </body>
        <!-- left arm: shoulder 1.5 kg (in the chest), upper arm 1.8, forearm 1.0125, hand 0.5625 -->
        <geom name="left_shoulder" type="sphere" pos="-0.02405 0.18311 0.2435" size="0.05" mass="1.5" class="nocontact"/>
        <body name="left_upper_arm" pos="-0.02405 0.18311 0.2435">
          <joint name="left_shoulder_x" class="shoulder" range="-0.5 3.14"/>
          <joint name="left_shoulder_y" class="shoulder" axis="0 1 0" range="-3.14 0.7"/>
          <joint name="left_shoulder_z" class="shoulder" axis="0 0 1" range="-1.5 1.5"/>
          <geom name="left_upper_arm" type="capsule" fromto="0 0 -0.05 0 0 -0.23" size="0.045" mass="1.8"/>
          <body name="left_forearm" pos="0 0 -0.274788">
            <joint name="left_elbow_y" class="elbow"/>
            <geom name="left_forearm" type="capsule" fromto="0 0 -0.05 0 0 -0.2" size="0.04" mass="1.0125"/>
            <body name="left_hand" pos="0 0 -0.258947">
              <joint name="left_wrist_y" class="wrist"/>
              <geom name="left_hand" type="sphere" size="0.04" mass="0.5625"/>
            </body>
          </body>
        </body>
      </body>
      <!-- right leg: thigh (human 7.125 kg + exo link 1.5 kg), hip joint (0.375 + motor 2.5 kg) -->
      <body name="right_thigh" pos="0 -0.084887 0">
        <joint name="right_hip_x" class="hip_x"/>
        <joint name="right_hip_y" class="exo_hip"/>
        <joint name="right_hip_z" class="hip_z"/>
        <geom name="right_thigh" type="capsule" fromto="0 0 -0.06 0 0 -0.36" size="0.055" mass="7.125"/>
        <geom name="right_hip_human" type="sphere" size="0.04" mass="0.375" class="nocontact"/>
        <geom name="right_hip_motor" type="cylinder" pos="0 -0.09 0" zaxis="0 1 0" size="0.05 0.03" mass="2.5" class="exo"/>
        <geom name="right_thigh_link" type="box" pos="0 -0.075 -0.21" size="0.015 0.01 0.16" mass="1.5" class="exo"/>
        <site name="right_thigh_centre" pos="0 0 -0.24" size="0.02" rgba="1 0.6 0 1"/>
        <!-- shank (human 3.5625 + exo link 1.5), knee joint (0.375 + motor 3.0) -->
        <body name="right_shank" pos="0 0 -0.421546">
          <joint name="right_knee_y" class="exo_knee"/>
          <geom name="right_shank" type="capsule" fromto="0 0 -0.05 0 0 -0.36" size="0.05" mass="3.5625"/>
          <geom name="right_knee_human" type="sphere" size="0.04" mass="0.375" class="nocontact"/>
          <geom name="right_knee_motor" type="cylinder" pos="0 -0.085 0" zaxis="0 1 0" size="0.05 0.03" mass="3.0" class="exo"/>
          <geom name="right_shank_link" type="box" pos="0 -0.07 -0.2" size="0.015 0.01 0.15" mass="1.5" class="exo"/>
          <site name="right_shank_centre" pos="0 0 -0.19" size="0.02" rgba="1 0.6 0 1"/>
          <!-- foot (human 1.275 + exo plate 1.0), ankle joint (0.1875 + exo 0.5) -->
          <body name="right_foot" pos="0 0 -0.40987">
            <joint name="right_ankle_x" class="ankle_x"/>
            <joint name="right_ankle_y" class="ankle_y"/>
            <joint name="right_ankle_z" class="ankle_z"/>
            <geom name="right_foot" type="box" pos="0.045 0 -0.0225" size="0.0885 0.045 0.0275" mass="1.275" class="foot"/>
            <geom name="right_foot_plate" type="box" pos="0.045 0 -0.0225" size="0.08 0.04 0.02" mass="1.0" class="exo_inner"/>
            <geom name="right_ankle_human" type="sphere" size="0.03" mass="0.1875" class="nocontact"/>
            <geom name="right_ankle_exo" type="sphere" size="0.03" mass="0.5" class="exo_inner"/>
            <!-- foot-sole pressure cells: the corners where the sole's box contacts the ground -->
            <site name="right_heel_medial" class="cell" pos="-0.0335 0.035 -0.05"/>
            <site name="right_heel_lateral" class="cell" pos="-0.0335 -0.035 -0.05"/>
            <site name="right_toe_medial" class="cell" pos="0.1235 0.035 -0.05"/>
            <site name="right_toe_lateral" class="cell" pos="0.1235 -0.035 -0.05"/>
          </body>
        </body>
      </body>
      <!-- left leg: thigh (human 7.125 kg + exo link 1.5 kg), hip joint (0.375 + motor 2.5 kg) -->
      <body name="left_thigh" pos="0 0.084887 0">
        <joint name="left_hip_x" class="hip_x"/>
        <joint name="left_hip_y" class="exo_hip"/>
        <joint name="left_hip_z" class="hip_z"/>
        <geom name="left_thigh" type="capsule" fromto="0 0 -0.06 0 0 -0.36" size="0.055" mass="7.125"/>
        <geom name="left_hip_human" type="sphere" size="0.04" mass="0.375" class="nocontact"/>
        <geom name="left_hip_motor" type="cylinder" pos="0 0.09 0" zaxis="0 1 0" size="0.05 0.03" mass="2.5" class="exo"/>
        <geom name="left_thigh_link" type="box" pos="0 0.075 -0.21" size="0.015 0.01 0.16" mass="1.5" class="exo"/>
        <site name="left_thigh_centre" pos="0 0 -0.24" size="0.02" rgba="1 0.6 0 1"/>
        <!-- shank (human 3.5625 + exo link 1.5), knee joint (0.375 + motor 3.0) -->
        <body name="left_shank" pos="0 0 -0.421546">
          <joint name="left_knee_y" class="exo_knee"/>
          <geom name="left_shank" type="capsule" fromto="0 0 -0.05 0 0 -0.36" size="0.05" mass="3.5625"/>
          <geom name="left_knee_human" type="sphere" size="0.04" mass="0.375" class="nocontact"/>
          <geom name="left_knee_motor" type="cylinder" pos="0 0.085 0" zaxis="0 1 0" size="0.05 0.03" mass="3.0" class="exo"/>
          <geom name="left_shank_link" type="box" pos="0 0.07 -0.2" size="0.015 0.01 0.15" mass="1.5" class="exo"/>
          <site name="left_shank_centre" pos="0 0 -0.19" size="0.02" rgba="1 0.6 0 1"/>
          <!-- foot (human 1.275 + exo plate 1.0), ankle joint (0.1875 + exo 0.5) -->
          <body name="left_foot" pos="0 0 -0.40987">
            <joint name="left_ankle_x" class="ankle_x"/>
            <joint name="left_ankle_y" class="ankle_y"/>
            <joint name="left_ankle_z" class="ankle_z"/>
            <geom name="left_foot" type="box" pos="0.045 0 -0.0225" size="0.0885 0.045 0.0275" mass="1.275" class="foot"/>
            <geom name="left_foot_plate" type="box" pos="0.045 0 -0.0225" size="0.08 0.04 0.02" mass="1.0" class="exo_inner"/>
            <geom name="left_ankle_human" type="sphere" size="0.03" mass="0.1875" class="nocontact"/>
            <geom name="left_ankle_exo" type="sphere" size="0.03" mass="0.5" class="exo_inner"/>
            <!-- foot-sole pressure cells: the corners where the sole's box contacts the ground -->
            <site name="left_heel_medial" class="cell" pos="-0.0335 -0.035 -0.05"/>
            <site name="left_heel_lateral" class="cell" pos="-0.0335 0.035 -0.05"/>
            <site name="left_toe_medial" class="cell" pos="0.1235 -0.035 -0.05"/>
            <site name="left_toe_lateral" class="cell" pos="0.1235 0.035 -0.05"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="chest_x" joint="chest_x" ctrlrange="-400 400"/>
    <motor name="chest_y" joint="chest_y" ctrlrange="-400 400"/>
    <motor name="chest_z" joint="chest_z" ctrlrange="-400 400"/>
    <motor name="neck_x" joint="neck_x" ctrlrange="-100 100"/>
    <motor name="neck_y" joint="neck_y" ctrlrange="-100 100"/>
    <motor name="neck_z" joint="neck_z" ctrlrange="-100 100"/>
    <motor name="right_shoulder_x" joint="right_shoulder_x" ctrlrange="-200 200"/>
    <motor name="right_shoulder_y" joint="right_shoulder_y" ctrlrange="-200 200"/>
    <motor name="right_shoulder_z" joint="right_shoulder_z" ctrlrange="-200 200"/>
    <motor name="right_elbow_y" joint="right_elbow_y" ctrlrange="-120 120"/>
    <motor name="right_wrist_y" joint="right_wrist_y" ctrlrange="-20 20"/>
    <motor name="left_shoulder_x" joint="left_shoulder_x" ctrlrange="-200 200"/>
    <motor name="left_shoulder_y" joint="left_shoulder_y" ctrlrange="-200 200"/>
    <motor name="left_shoulder_z" joint="left_shoulder_z" ctrlrange="-200 200"/>
    <motor name="left_elbow_y" joint="left_elbow_y" ctrlrange="-120 120"/>
    <motor name="left_wrist_y" joint="left_wrist_y" ctrlrange="-20 20"/>
    <motor name="right_hip_x" joint="right_hip_x" ctrlrange="-300 300"/>
    <motor name="right_hip_y" joint="right_hip_y" ctrlrange="-1100 1100"/>
    <motor name="right_hip_z" joint="right_hip_z" ctrlrange="-300 300"/>
    <motor name="right_knee_y" joint="right_knee_y" ctrlrange="-1100 1100"/>
    <motor name="right_ankle_x" joint="right_ankle_x" ctrlrange="-180 180"/>
    <motor name="right_ankle_y" joint="right_ankle_y" ctrlrange="-180 180"/>
    <motor name="right_ankle_z" joint="right_ankle_z" ctrlrange="-180 180"/>
    <motor name="left_hip_x" joint="left_hip_x" ctrlrange="-300 300"/>
    <motor name="left_hip_y" joint="left_hip_y" ctrlrange="-1100 1100"/>
    <motor name="left_hip_z" joint="left_hip_z" ctrlrange="-300 300"/>
    <motor name="left_knee_y" joint="left_knee_y" ctrlrange="-1100 1100"/>
    <motor name="left_ankle_x" joint="left_ankle_x" ctrlrange="-180 180"/>
    <motor name="left_ankle_y" joint="left_ankle_y" ctrlrange="-180 180"/>
    <motor name="left_ankle_z" joint="left_ankle_z" ctrlrange="-180 180"/>
  </actuator>
  <sensor>
    <framepos name="pelvis_pos" objtype="site" objname="pelvis_imu"/>
    <velocimeter name="pelvis_vel" site="pelvis_imu"/>
    <gyro name="pelvis_gyro" site="pelvis_imu"/>
    <framequat name="pelvis_quat" objtype="site" objname="pelvis_imu"/>
    <jointpos name="right_hip_x_pos" joint="right_hip_x"/>
    <jointpos name="right_hip_y_pos" joint="right_hip_y"/>
    <jointpos name="right_hip_z_pos" joint="right_hip_z"/>
    <jointpos name="right_knee_y_pos" joint="right_knee_y"/>
    <jointpos name="left_hip_x_pos" joint="left_hip_x"/>
    <jointpos name="left_hip_y_pos" joint="left_hip_y"/>
    <jointpos name="left_hip_z_pos" joint="left_hip_z"/>
    <jointpos name="left_knee_y_pos" joint="left_knee_y"/>
    <touch name="right_heel_medial" site="right_heel_medial"/>
    <touch name="right_heel_lateral" site="right_heel_lateral"/>
    <touch name="right_toe_medial" site="right_toe_medial"/>
    <touch name="right_toe_lateral" site="right_toe_lateral"/>
    <touch name="left_heel_medial" site="left_heel_medial"/>
    <touch name="left_heel_lateral" site="left_heel_lateral"/>
    <touch name="left_toe_medial" site="left_toe_medial"/>
    <touch name="left_toe_lateral" site="left_toe_lateral"/>
    <framepos name="right_thigh_centre_pos" objtype="site" objname="right_thigh_centre"/>
    <framepos name="right_shank_centre_pos" objtype="site" objname="right_shank_centre"/>
    <framepos name="left_thigh_centre_pos" objtype="site" objname="left_thigh_centre"/>
    <framepos name="left_shank_centre_pos" objtype="site" objname="left_shank_centre"/>
  </sensor>
</mujoco>
