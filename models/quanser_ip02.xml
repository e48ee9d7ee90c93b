<!-- Quanser IP02 linear servo cart with its long single pendulum (MuJoCo 2.2.2 MJCF), driven in volts.
     Every number is from Quanser's public IP02 material; docs/plants.md cites each and derives the MuJoCo values:
       cart Mc = 0.57 kg, viscous Beq = 4.3 N s/m; motor Rm = 2.6 Ohm, Kt = Km = 7.67e-3 (N m/A, V s/rad),
       rotor Jm = 3.9e-7 kg m^2, gearbox Kg = 3.71 (efficiencies 1, as Quanser's model), pinion r = 6.35e-3 m;
       long pendulum mp = 0.230 kg, length 0.6413 m, centre of mass 0.3302 m from the pivot, Bp = 0.0024 N m s/rad.
     What MuJoCo does with them (ctrl = the amplifier's output voltage V, the controller's u):
       motor force on the cart  F = Kg Kt / (Rm r) V - Kg^2 Kt Km / (Rm r^2) x_dot
                                  = 1.723543307 N/V * V - 7.723563982 N s/m * x_dot     (general actuator, affine bias)
       rotor inertia reflected to the cart Kg^2 Jm / r^2 = 0.1331266415 kg                  (slide joint armature)
       pendulum inertia about its centre of mass mp L^2 / 12 = 7.882592e-3 kg m^2 (a uniform rod)
     The amplifier saturates at +-10 V (ctrlrange). The rail's end stops are a joint limit at +-0.4 m (the cart's
     usable travel on the IP02's track; adjust with the slide joint's range). Dry friction is frictionloss on the
     joints, 0 here (Quanser gives none; scenarios set plant.cart_friction_N / plant.hinge_friction_Nm). MuJoCo's
     friction loss is a soft constraint: solimpfriction 0.999-0.9999 (the default 0.9-0.95 lets a cart under half
     its friction level creep at 1.4 mm/s) holds it to about 13 um/s there (tests/plant/test_ip02.cpp).
     Sign convention as models/cartpole.xml: theta = +qpos[pole_hinge]; the hinge axis is -y, so a positive cart
     force tips the pole top toward -x (theta_ddot > 0). Geoms are visual only (no collisions). -->
<mujoco model="quanser_ip02">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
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
    <geom name="track" type="box" pos="0 0 -0.03" size="0.5 0.03 0.01" rgba="0.5 0.5 0.5 1" contype="0" conaffinity="0"/>
    <geom name="stop_left" type="box" pos="-0.47 0 0" size="0.01 0.04 0.04" rgba="0.7 0.2 0.2 1" contype="0" conaffinity="0"/>
    <geom name="stop_right" type="box" pos="0.47 0 0" size="0.01 0.04 0.04" rgba="0.7 0.2 0.2 1" contype="0" conaffinity="0"/>
    <body name="cart" pos="0 0 0">
      <joint name="cart_slide" type="slide" axis="1 0 0" limited="true" range="-0.4 0.4" damping="4.3"
             armature="0.1331266414532829" frictionloss="0" solimpfriction="0.999 0.9999 0.001"/>
      <inertial pos="0 0 0" mass="0.57" diaginertia="1e-3 1e-3 1e-3"/>
      <geom name="cart_box" type="box" size="0.05 0.05 0.025" rgba="0.2 0.4 0.8 1" contype="0" conaffinity="0"/>
      <body name="pole" pos="0 0 0">
        <joint name="pole_hinge" type="hinge" axis="0 -1 0" pos="0 0 0" damping="0.0024" armature="0" frictionloss="0"
               solimpfriction="0.999 0.9999 0.001"/>
        <inertial pos="0 0 0.3302" mass="0.230" diaginertia="0.007882592391666667 0.007882592391666667 1e-6"/>
        <geom name="pole_rod" type="capsule" fromto="0 0 0 0 0 0.6413" size="0.006" rgba="0.9 0.6 0.1 1" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <general name="motor" joint="cart_slide" gear="1" gaintype="fixed" gainprm="1.723543307086614"
             biastype="affine" biasprm="0 0 -7.723563981647962" ctrllimited="true" ctrlrange="-10 10"/>
  </actuator>
</mujoco>
