<!--
  Hopper for mo-hopper-2d-v4: a torso on one leg (thigh, leg, foot) in the x-z plane.

  Written for libmofb. The physical parameters are those of Gymnasium's hopper.xml as used by
  the v4 environments (the legacy file in global coordinates, angles in degrees; also the same
  numbers as openai/gym's gym/envs/mujoco/assets/hopper.xml). Here every body frame sits on the
  joint it hangs from and geometry is given in local coordinates, so positions read as offsets:
  the world positions, sizes, axes, ranges, frictions and contact parameters are unchanged.
  Cameras, lights and materials are left out: nothing here renders.

  World heights of the reference, for checking the offsets below:
    torso capsule 1.45 .. 1.05, hip 1.05, thigh capsule 1.05 .. 0.6, knee 0.6,
    leg capsule 0.6 .. 0.1, ankle 0.1, foot capsule x -0.13 .. 0.26 at height 0.1.
-->
<mujoco model="mofb_hopper">
  <!-- Reference: angle="degree", inertia from the geoms (density 1000, MuJoCo's default). -->
  <compiler angle="degree" inertiafromgeom="true"/>

  <!-- Reference: RK4 at 0.002 s; frame_skip 4 (hopper_v4.py) gives dt 0.008. Gravity and the
       solver are MuJoCo's defaults there too. -->
  <option timestep="0.002" integrator="RK4"/>

  <default>
    <!-- Reference defaults: every joint limited, armature 1 and damping 1 (the root joints
         override these below). -->
    <joint limited="true" armature="1" damping="1"/>
    <!-- Reference geom defaults: condim 1, margin 1 mm, soft contacts solimp .8 .8 .01 and
         solref .02 1; every geom collides with every other (contype = conaffinity = 1). -->
    <geom contype="1" conaffinity="1" condim="1" margin="0.001" solimp="0.8 0.8 0.01"
          solref="0.02 1"/>
    <!-- Reference motor default (each actuator below widens the range to [-1, 1]). -->
    <motor ctrllimited="true" ctrlrange="-0.4 0.4"/>
  </default>

  <worldbody>
    <!-- Reference floor: a plane with condim 3 and the default friction 1 0.005 0.0001. -->
    <geom name="floor" type="plane" size="20 20 0.125" condim="3"/>

    <body name="torso" pos="0 0 1.25">
      <!-- Planar root: slide in x, slide in z (ref 1.25, so qpos[1] is the torso's height)
           and pitch about y; unlimited, without armature, damping or stiffness. -->
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" armature="0" damping="0"
             stiffness="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" ref="1.25" limited="false" armature="0"
             damping="0" stiffness="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false" armature="0" damping="0"
             stiffness="0"/>
      <geom name="torso_geom" type="capsule" fromto="0 0 0.2 0 0 -0.2" size="0.05"
            friction="0.9"/>

      <!-- Hip at world height 1.05. -->
      <body name="thigh" pos="0 0 -0.2">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
        <geom name="thigh_geom" type="capsule" fromto="0 0 0 0 0 -0.45" size="0.05"
              friction="0.9"/>

        <!-- Knee at world height 0.6. -->
        <body name="leg" pos="0 0 -0.45">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
          <geom name="leg_geom" type="capsule" fromto="0 0 0 0 0 -0.5" size="0.04"
                friction="0.9"/>

          <!-- Ankle at world height 0.1; the foot reaches 0.13 back and 0.26 forward. -->
          <body name="foot" pos="0 0 -0.5">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" range="-45 45"/>
            <geom name="foot_geom" type="capsule" fromto="-0.13 0 0 0.26 0 0" size="0.06"
                  friction="2.0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Reference actuators: one torque motor per leg joint, gear 200, control in [-1, 1]. -->
  <actuator>
    <motor name="thigh_motor" joint="thigh_joint" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
    <motor name="leg_motor" joint="leg_joint" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
    <motor name="foot_motor" joint="foot_joint" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
