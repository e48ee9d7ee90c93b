<!-- A second cart-pole for the plant tests: other joint names (rail, pivot), other parameters, extra
     visual geoms, an actuator, an Euler integrator, and a hinge axis of +y, so theta = -qpos[pivot]
     (load with hinge_sign = -1). The hinge sits 2 cm below the pole body's origin and the pole's inertia
     is given in a principal frame turned 90 degrees about z (its first principal axis is the hinge axis).
     Intended parameters (the tests check them):
       M = 1.0 kg, m = 0.1 kg, I = 0.0084 kg m^2 about the hinge axis through the pole's CoM,
       l = 0.5 m (hinge at z = -0.02 of the pole body, CoM at z = 0.48), b = 0.05 N s/m, g = 9.81 m/s^2,
       rail [-0.8, 0.8] m, timestep 0.002 s, Euler. -->
<mujoco model="other_cartpole">
  <compiler angle="degree" inertiafromgeom="false"/>
  <option timestep="0.002" integrator="Euler" gravity="0 0 -9.81"/>
  <default>
    <geom contype="0" conaffinity="0" rgba="0.6 0.6 0.6 1"/>
  </default>
  <worldbody>
    <light name="sun" pos="0 0 5" dir="0 0 -1" directional="true"/>
    <camera name="front" pos="0 -3 0.8" xyaxes="1 0 0 0 0 1"/>
    <geom name="track" type="box" pos="0 0 0.44" size="1 0.02 0.01"/>
    <body name="trolley" pos="0 0 0.5">
      <joint name="rail" type="slide" axis="1 0 0" limited="true" range="-0.8 0.8" damping="0.05"/>
      <inertial pos="0 0 0" mass="1.0" diaginertia="0.01 0.01 0.01"/>
      <geom name="body" type="box" size="0.15 0.08 0.04" rgba="0.3 0.7 0.3 1"/>
      <geom name="wheel_l" type="cylinder" pos="-0.1 0 -0.05" zaxis="0 1 0" size="0.02 0.09"/>
      <geom name="wheel_r" type="cylinder" pos="0.1 0 -0.05" zaxis="0 1 0" size="0.02 0.09"/>
      <body name="arm" pos="0 0 0.06">
        <joint name="pivot" type="hinge" axis="0 1 0" pos="0 0 -0.02"/>
        <inertial pos="0 0 0.48" mass="0.1" euler="0 0 90" diaginertia="0.0084 0.009 0.001"/>
        <geom name="rod" type="capsule" fromto="0 0 -0.02 0 0 0.98" size="0.01" rgba="0.8 0.3 0.3 1"/>
        <geom name="tip" type="sphere" pos="0 0 0.98" size="0.03"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="push" joint="rail" gear="1" ctrllimited="true" ctrlrange="-10 10"/>
  </actuator>
</mujoco>
