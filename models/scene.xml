<mujoco model="mjlander scene">
  <!-- World: x north, y west, z up (m); MuJoCo default gravity 9.81 m/s^2 down. -->
  <include file="quadrotor.xml"/>
  <include file="deck.xml"/>

  <!-- 1 ms physics step; implicitfast integrates the legs' damping implicitly -->
  <!-- elliptic friction cones with impratio 10: stiff friction, so a parked vehicle does not creep -->
  <option timestep="0.001" integrator="implicitfast" cone="elliptic" impratio="10"/>

  <statistic center="0 0 0" extent="10"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.35 0.35 0.35" specular="0 0 0"/>
    <rgba haze="0.6 0.7 0.8 1"/>
    <global azimuth="-130" elevation="-20" offwidth="1920" offheight="1080"/>
    <quality shadowsize="1024"/>
    <map znear="0.05" zfar="5000"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.95 0.97 1" width="512" height="3072"/>
    <texture name="sea" type="2d" builtin="checker" rgb1="0.1 0.25 0.4" rgb2="0.12 0.28 0.44" width="512" height="512"/>
    <material name="sea" texture="sea" texrepeat="400 400" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 200" dir="0.3 0.2 -1" directional="true" diffuse="0.8 0.8 0.8"/>
    <!-- sea surface, visual only, 28 m below the vehicle's start -->
    <geom name="sea" type="plane" pos="0 0 -28" size="3000 3000 1" material="sea" group="2" contype="0" conaffinity="0"/>
    <camera name="wide" pos="0 -60 30" xyaxes="1 0 0 0 0.45 1" mode="fixed"/>
  </worldbody>

  <equality>
    <!-- deck lock (harpoon grid): off until the landing controller engages it; the loop sets its
         relative pose to the vehicle's pose on the deck at that moment -->
    <weld name="deck_lock" body1="deck" body2="quadrotor" active="false" solref="0.02 1"/>
  </equality>

  <keyframe>
    <!-- hover: sum of thrust = m g = 981 N, 245.25 rad/s on each motor (K = 1 N/(rad/s)) -->
    <key name="hover" ctrl="245.25 245.25 245.25 245.25 0 0 0 0"/>
  </keyframe>
</mujoco>
