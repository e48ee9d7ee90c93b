<!-- Built-in cart-pole of ipbench (MuJoCo 2.2.2 MJCF).
     Parameters are the "paper" preset of src/plant/cartpole_plant.cpp (the single source of the
     preset values; a unit test checks that this file matches it):
       M = 0.5 kg cart, m = 0.2 kg pole, I = 0.3 kg m^2 about the pole's centre of mass,
       l = 0.3 m pivot to pole centre of mass, b = 0.1 N s/m cart damping, g = 9.8 m/s^2.
     Sign convention: theta = +qpos[pole_hinge]. The hinge axis is -y, so a positive angle tips the
     pole top toward -x, which is where a positive (+x) cart force tips it (theta_ddot > 0).
     Geoms are visual only (no collisions); every joint range needs limited="true" (no autolimits). -->
<mujoco model="ipbench_cartpole">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.8"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.15 0.2" width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
  </asset>
  <worldbody>
    <light name="key" pos="0 -3 3" dir="0 1 -1" diffuse="0.8 0.8 0.8" directional="true"/>
    <light name="top" pos="0 0 4" dir="0 0 -1" diffuse="0.4 0.4 0.4"/>
    <camera name="side" pos="0 -2.5 0.3" xyaxes="1 0 0 0 0 1" fovy="45"/>
    <geom name="floor" type="plane" pos="0 0 -0.3" size="3 3 0.1" material="grid" contype="0" conaffinity="0"/>
    <geom name="rail" type="capsule" fromto="-1.1 0 0 1.1 0 0" size="0.01" rgba="0.5 0.5 0.5 1" contype="0" conaffinity="0"/>
    <geom name="stop_left" type="box" pos="-1.12 0 0" size="0.01 0.04 0.04" rgba="0.7 0.2 0.2 1" contype="0" conaffinity="0"/>
    <geom name="stop_right" type="box" pos="1.12 0 0" size="0.01 0.04 0.04" rgba="0.7 0.2 0.2 1" contype="0" conaffinity="0"/>
    <body name="cart" pos="0 0 0">
      <joint name="cart_slide" type="slide" axis="1 0 0" limited="true" range="-1 1" damping="0.1"/>
      <inertial pos="0 0 0" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/>
      <geom name="cart_box" type="box" size="0.1 0.05 0.04" rgba="0.2 0.4 0.8 1" contype="0" conaffinity="0"/>
      <body name="pole" pos="0 0 0">
        <joint name="pole_hinge" type="hinge" axis="0 -1 0" pos="0 0 0" damping="0" armature="0" frictionloss="0"/>
        <inertial pos="0 0 0.3" mass="0.2" diaginertia="0.3 0.3 1e-6"/>
        <geom name="pole_capsule" type="capsule" fromto="0 0 0 0 0 0.6" size="0.015" rgba="0.9 0.6 0.1 1" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
