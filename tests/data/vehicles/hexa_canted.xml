<mujoco model="hexa_canted">
  <!--
    A user's own vehicle for mjlander's tests (issue 30; the convention: docs/aircraft.md and
    mjlander/vehicle/user_mjcf.py): a 49 kg hexacopter, its rotors 1 m out and canted 5 deg
    about their arms (the lateral thrust adds to each rotor's drag torque in yaw), its mass and
    inertia from its parts (MuJoCo's compiler: each geom's mass), a battery under the hub
    putting the centre of mass 0.1 m below the body's origin, four sprung legs of its own.
    Menagerie-style: visual and collision classes, thrust actuators named as the Skydio X2's
    (the gear's yaw sign is the spin; mjlander replaces their constants with the scenario's).
    Made by hand from a few lines of Python (sites at 30 + 60 k deg); our numbers throughout.
  -->
  <compiler angle="degree" autolimits="true"/>
  <default>
    <default class="hexa">
      <default class="visual">
        <geom group="2" contype="0" conaffinity="0" rgba="0.3 0.3 0.35 1"/>
      </default>
      <default class="prop">
        <geom type="cylinder" group="2" contype="0" conaffinity="0" mass="0" rgba="0.2 0.6 0.9 0.3"/>
      </default>
      <default class="foot">
        <geom type="sphere" group="3" condim="3" friction="0.8 0.02 0.001" solref="0.005 1" solimp="0.95 0.99 0.001"/>
      </default>
      <default class="leg">
        <joint type="slide" axis="0 0 1" range="0 0.25" stiffness="2500" damping="220" armature="0.5"/>
      </default>
      <default class="rotor">
        <motor ctrlrange="0 200"/>
      </default>
    </default>
  </default>
  <worldbody>
    <body name="hexa" pos="0 0 1" childclass="hexa">
      <freejoint/>
      <geom name="hub" class="visual" type="box" size="0.25 0.25 0.08" mass="20"/>
      <geom name="battery" class="visual" type="box" pos="0 0 -0.2" size="0.2 0.15 0.08" mass="12" rgba="0.8 0.5 0.1 1"/>
      <geom name="nose" class="visual" type="box" pos="0.3 0 0" size="0.05 0.05 0.05" mass="0" rgba="0.9 0.2 0.1 1"/>
      <geom class="visual" type="capsule" fromto="0 0 0 0.866025 0.500000 0" size="0.03" mass="1.0"/>
      <geom class="visual" type="capsule" fromto="0 0 0 0.000000 1.000000 0" size="0.03" mass="1.0"/>
      <geom class="visual" type="capsule" fromto="0 0 0 -0.866025 0.500000 0" size="0.03" mass="1.0"/>
      <geom class="visual" type="capsule" fromto="0 0 0 -0.866025 -0.500000 0" size="0.03" mass="1.0"/>
      <geom class="visual" type="capsule" fromto="0 0 0 -0.000000 -1.000000 0" size="0.03" mass="1.0"/>
      <geom class="visual" type="capsule" fromto="0 0 0 0.866025 -0.500000 0" size="0.03" mass="1.0"/>
      <geom class="visual" type="cylinder" pos="0.866025 0.500000 0.05" size="0.07 0.05" mass="1.5" rgba="0.1 0.1 0.1 1"/>
      <geom class="prop" pos="0.866025 0.500000 0.1" axisangle="0.866025 0.500000 0 -5" size="0.45 0.005"/>
      <geom class="visual" type="cylinder" pos="0.000000 1.000000 0.05" size="0.07 0.05" mass="1.5" rgba="0.1 0.1 0.1 1"/>
      <geom class="prop" pos="0.000000 1.000000 0.1" axisangle="0.000000 1.000000 0 5" size="0.45 0.005"/>
      <geom class="visual" type="cylinder" pos="-0.866025 0.500000 0.05" size="0.07 0.05" mass="1.5" rgba="0.1 0.1 0.1 1"/>
      <geom class="prop" pos="-0.866025 0.500000 0.1" axisangle="-0.866025 0.500000 0 -5" size="0.45 0.005"/>
      <geom class="visual" type="cylinder" pos="-0.866025 -0.500000 0.05" size="0.07 0.05" mass="1.5" rgba="0.1 0.1 0.1 1"/>
      <geom class="prop" pos="-0.866025 -0.500000 0.1" axisangle="-0.866025 -0.500000 0 5" size="0.45 0.005"/>
      <geom class="visual" type="cylinder" pos="-0.000000 -1.000000 0.05" size="0.07 0.05" mass="1.5" rgba="0.1 0.1 0.1 1"/>
      <geom class="prop" pos="-0.000000 -1.000000 0.1" axisangle="-0.000000 -1.000000 0 -5" size="0.45 0.005"/>
      <geom class="visual" type="cylinder" pos="0.866025 -0.500000 0.05" size="0.07 0.05" mass="1.5" rgba="0.1 0.1 0.1 1"/>
      <geom class="prop" pos="0.866025 -0.500000 0.1" axisangle="0.866025 -0.500000 0 5" size="0.45 0.005"/>
      <site name="rotor1" pos="0.866025 0.500000 0.1" axisangle="0.866025 0.500000 0 -5"/>
      <site name="rotor2" pos="0.000000 1.000000 0.1" axisangle="0.000000 1.000000 0 5"/>
      <site name="rotor3" pos="-0.866025 0.500000 0.1" axisangle="-0.866025 0.500000 0 -5"/>
      <site name="rotor4" pos="-0.866025 -0.500000 0.1" axisangle="-0.866025 -0.500000 0 5"/>
      <site name="rotor5" pos="-0.000000 -1.000000 0.1" axisangle="-0.000000 -1.000000 0 -5"/>
      <site name="rotor6" pos="0.866025 -0.500000 0.1" axisangle="0.866025 -0.500000 0 5"/>
      <body name="leg1" pos="0.55 0.55 -0.15">
        <joint name="leg1" class="leg"/>
        <geom class="visual" type="capsule" fromto="0 0 0.1 0 0 -0.5" size="0.02" mass="0.4"/>
        <geom name="foot1" class="foot" pos="0 0 -0.5" size="0.05" mass="0.1"/>
      </body>
      <body name="leg2" pos="-0.55 0.55 -0.15">
        <joint name="leg2" class="leg"/>
        <geom class="visual" type="capsule" fromto="0 0 0.1 0 0 -0.5" size="0.02" mass="0.4"/>
        <geom name="foot2" class="foot" pos="0 0 -0.5" size="0.05" mass="0.1"/>
      </body>
      <body name="leg3" pos="-0.55 -0.55 -0.15">
        <joint name="leg3" class="leg"/>
        <geom class="visual" type="capsule" fromto="0 0 0.1 0 0 -0.5" size="0.02" mass="0.4"/>
        <geom name="foot3" class="foot" pos="0 0 -0.5" size="0.05" mass="0.1"/>
      </body>
      <body name="leg4" pos="0.55 -0.55 -0.15">
        <joint name="leg4" class="leg"/>
        <geom class="visual" type="capsule" fromto="0 0 0.1 0 0 -0.5" size="0.02" mass="0.4"/>
        <geom name="foot4" class="foot" pos="0 0 -0.5" size="0.05" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor class="rotor" name="thrust1" site="rotor1" gear="0 0 1 0 0 0.02"/>
    <motor class="rotor" name="thrust2" site="rotor2" gear="0 0 1 0 0 -0.02"/>
    <motor class="rotor" name="thrust3" site="rotor3" gear="0 0 1 0 0 0.02"/>
    <motor class="rotor" name="thrust4" site="rotor4" gear="0 0 1 0 0 -0.02"/>
    <motor class="rotor" name="thrust5" site="rotor5" gear="0 0 1 0 0 0.02"/>
    <motor class="rotor" name="thrust6" site="rotor6" gear="0 0 1 0 0 -0.02"/>
  </actuator>
</mujoco>
