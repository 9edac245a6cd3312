<mujoco model="quadrotor">
  <!--
    Heavy-lift quadrotor of Mordaunt & Wang, Table 1, with a rudder under each propeller.

    Frames: body x forward, y left, z up. Motors are numbered as in eq. (10) of the paper:
      u_theta = K L (u1 - u2)   torque about body +y: motor 1 at -x, motor 2 at +x
      u_phi   = K L (u3 - u4)   torque about body +x: motor 3 at +y, motor 4 at -y
      u_psi   = K K_psi (u1 + u2 - u3 - u4): reaction torque +z for motors 1, 2 and -z for 3, 4
    Actuator control is motor speed in rad/s; gear = (0 0 K 0 0 +-K*K_psi) puts thrust T = K u and the
    reaction torque K_psi T in one site actuator. K = 1 N/(rad/s), K_psi = 0.5 m, omega_max = 500 rad/s.
    The Python model loader rewrites these numbers from the scenario with MjSpec.

    Rudders: one site actuator per rudder, control = deflection in rad (limit 15 deg), force along the
    tangent that yaws the body +z. The controller writes each rudder's gain (N/rad) from its
    propeller's thrust every control step; the value here is the hover value, 0.15 * 245.25 N / 15 deg.

    Landing gear: four sprung, damped slide legs. Leg bodies weigh 0.1 g and the loader subtracts them
    from the hub, so the vehicle's total mass and inertia are exactly the scenario's. Armature gives the
    leg dof the inertia of a real leg (1 kg) without adding to the vehicle's rotational inertia.
  -->
  <compiler autolimits="true" angle="radian"/>

  <default>
    <default class="quadrotor">
      <geom density="0"/>
      <default class="visual">
        <geom group="2" contype="0" conaffinity="0"/>
      </default>
      <default class="collision">
        <geom group="3" contype="1" conaffinity="1" condim="3" friction="0.8 0.02 0.001" solref="0.005 1" solimp="0.95 0.99 0.001"/>
      </default>
      <default class="thrust">
        <!-- ctrl: motor speed, rad/s, 0..omega_max (Table 1) -->
        <general ctrlrange="0 500" gainprm="1"/>
      </default>
      <default class="rudder">
        <!-- ctrl: rudder deflection, rad, +-15 deg (section 4.1) -->
        <general ctrlrange="-0.2617993877991494 0.2617993877991494" gainprm="140.522"/>
      </default>
      <default class="leg">
        <!-- stiffness N/m, damping N s/m, stroke m: overridden by the scenario's gear block -->
        <joint type="slide" axis="0 0 1" range="0 0.3" stiffness="4000" damping="400" armature="1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="quadrotor" childclass="quadrotor">
      <freejoint name="root"/>
      <!-- m = 100 kg, J = diag(0.1, 0.1, 0.01) kg m^2 (Table 1), less the legs (set by the loader) -->
      <inertial pos="0 0 0" mass="100" diaginertia="0.1 0.1 0.01"/>
      <camera name="track" mode="track" pos="-6 0 2.5" xyaxes="0 -1 0 0.35 0 1"/>
      <site name="imu" pos="0 0 0"/>
      <geom name="hub" class="visual" type="box" size="0.3 0.3 0.12" rgba="0.85 0.85 0.8 1"/>
      <geom name="arm12" class="visual" type="capsule" fromto="-0.75 0 0 0.75 0 0" size="0.04" rgba="0.2 0.2 0.2 1"/>
      <geom name="arm34" class="visual" type="capsule" fromto="0 -0.75 0 0 0.75 0" size="0.04" rgba="0.2 0.2 0.2 1"/>
      <geom name="nose" class="visual" type="box" pos="0.35 0 0" size="0.06 0.06 0.06" rgba="0.9 0.2 0.1 1"/>
      <geom name="prop1" class="visual" type="cylinder" pos="-0.75 0 0.08" size="0.55 0.01" rgba="0.3 0.5 0.9 0.35"/>
      <geom name="prop2" class="visual" type="cylinder" pos="0.75 0 0.08" size="0.55 0.01" rgba="0.3 0.5 0.9 0.35"/>
      <geom name="prop3" class="visual" type="cylinder" pos="0 0.75 0.08" size="0.55 0.01" rgba="0.9 0.6 0.2 0.35"/>
      <geom name="prop4" class="visual" type="cylinder" pos="0 -0.75 0.08" size="0.55 0.01" rgba="0.9 0.6 0.2 0.35"/>
      <geom name="rudderfin1" class="visual" type="box" pos="-0.75 0 -0.15" size="0.2 0.01 0.08" rgba="0.3 0.3 0.3 1"/>
      <geom name="rudderfin2" class="visual" type="box" pos="0.75 0 -0.15" size="0.2 0.01 0.08" rgba="0.3 0.3 0.3 1"/>
      <geom name="rudderfin3" class="visual" type="box" pos="0 0.75 -0.15" size="0.01 0.2 0.08" rgba="0.3 0.3 0.3 1"/>
      <geom name="rudderfin4" class="visual" type="box" pos="0 -0.75 -0.15" size="0.01 0.2 0.08" rgba="0.3 0.3 0.3 1"/>
      <!-- rotor sites, L = 0.75 m (Table 1), numbered as in eq. (10) -->
      <site name="rotor1" pos="-0.75 0 0.08"/>
      <site name="rotor2" pos="0.75 0 0.08"/>
      <site name="rotor3" pos="0 0.75 0.08"/>
      <site name="rotor4" pos="0 -0.75 0.08"/>
      <!-- rudder sites under each propeller -->
      <site name="rudder1" pos="-0.75 0 -0.15"/>
      <site name="rudder2" pos="0.75 0 -0.15"/>
      <site name="rudder3" pos="0 0.75 -0.15"/>
      <site name="rudder4" pos="0 -0.75 -0.15"/>
      <!-- landing gear: four sprung, damped legs on the diagonals -->
      <body name="leg1" pos="0.7 0.7 -0.2">
        <joint name="leg1" class="leg"/>
        <inertial pos="0 0 -0.45" mass="0.0001" diaginertia="1e-8 1e-8 1e-8"/>
        <geom name="strut1" class="visual" type="capsule" fromto="0 0 0.15 0 0 -0.45" size="0.025" rgba="0.4 0.4 0.4 1"/>
        <geom name="foot1" class="collision" type="sphere" pos="0 0 -0.45" size="0.06" rgba="0.1 0.1 0.1 1"/>
        <site name="foot1" pos="0 0 -0.45" size="0.075"/>
      </body>
      <body name="leg2" pos="-0.7 0.7 -0.2">
        <joint name="leg2" class="leg"/>
        <inertial pos="0 0 -0.45" mass="0.0001" diaginertia="1e-8 1e-8 1e-8"/>
        <geom name="strut2" class="visual" type="capsule" fromto="0 0 0.15 0 0 -0.45" size="0.025" rgba="0.4 0.4 0.4 1"/>
        <geom name="foot2" class="collision" type="sphere" pos="0 0 -0.45" size="0.06" rgba="0.1 0.1 0.1 1"/>
        <site name="foot2" pos="0 0 -0.45" size="0.075"/>
      </body>
      <body name="leg3" pos="-0.7 -0.7 -0.2">
        <joint name="leg3" class="leg"/>
        <inertial pos="0 0 -0.45" mass="0.0001" diaginertia="1e-8 1e-8 1e-8"/>
        <geom name="strut3" class="visual" type="capsule" fromto="0 0 0.15 0 0 -0.45" size="0.025" rgba="0.4 0.4 0.4 1"/>
        <geom name="foot3" class="collision" type="sphere" pos="0 0 -0.45" size="0.06" rgba="0.1 0.1 0.1 1"/>
        <site name="foot3" pos="0 0 -0.45" size="0.075"/>
      </body>
      <body name="leg4" pos="0.7 -0.7 -0.2">
        <joint name="leg4" class="leg"/>
        <inertial pos="0 0 -0.45" mass="0.0001" diaginertia="1e-8 1e-8 1e-8"/>
        <geom name="strut4" class="visual" type="capsule" fromto="0 0 0.15 0 0 -0.45" size="0.025" rgba="0.4 0.4 0.4 1"/>
        <geom name="foot4" class="collision" type="sphere" pos="0 0 -0.45" size="0.06" rgba="0.1 0.1 0.1 1"/>
        <site name="foot4" pos="0 0 -0.45" size="0.075"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- thrust T_i = K u_i along body z, reaction torque +-K_psi T_i about body z (eq. 10) -->
    <general name="thrust1" class="thrust" site="rotor1" gear="0 0 1 0 0 0.5"/>
    <general name="thrust2" class="thrust" site="rotor2" gear="0 0 1 0 0 0.5"/>
    <general name="thrust3" class="thrust" site="rotor3" gear="0 0 1 0 0 -0.5"/>
    <general name="thrust4" class="thrust" site="rotor4" gear="0 0 1 0 0 -0.5"/>
    <!-- rudder lateral force along the tangent that yaws the body +z: z_hat x r_hat -->
    <general name="rudder1" class="rudder" site="rudder1" gear="0 -1 0 0 0 0"/>
    <general name="rudder2" class="rudder" site="rudder2" gear="0 1 0 0 0 0"/>
    <general name="rudder3" class="rudder" site="rudder3" gear="-1 0 0 0 0 0"/>
    <general name="rudder4" class="rudder" site="rudder4" gear="1 0 0 0 0 0"/>
  </actuator>

  <sensor>
    <!-- normal contact force on each foot, N (sum over contacts inside the site) -->
    <touch name="touch1" site="foot1"/>
    <touch name="touch2" site="foot2"/>
    <touch name="touch3" site="foot3"/>
    <touch name="touch4" site="foot4"/>
  </sensor>
</mujoco>
