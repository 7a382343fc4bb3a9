<!--
  Half-cheetah for mo-halfcheetah-v4: a planar torso with a head, a back leg and a front leg
  (thigh, shin, foot each), moving in the x-z plane.

  Written for libmofb. The physical parameters are those of Gymnasium's half_cheetah.xml as
  used by the v4 environments (also the same numbers as openai/gym's
  gym/envs/mujoco/assets/half_cheetah.xml): local coordinates, angles in radians. Cameras,
  lights and materials are left out: nothing here renders.

  Order of the degrees of freedom (qpos and qvel):
    rootx, rootz, rooty, bthigh, bshin, bfoot, fthigh, fshin, ffoot.
  Order of the actuators: bthigh, bshin, bfoot, fthigh, fshin, ffoot.
-->
<mujoco model="mofb_half_cheetah">
  <!-- Reference: masses from the geoms' volumes, rescaled to a total of 14 kg. -->
  <compiler angle="radian" inertiafromgeom="true" settotalmass="14"/>

  <!-- Reference: semi-implicit Euler (MuJoCo's default) at 0.01 s; frame_skip 5
       (half_cheetah_v4.py) gives dt 0.05. -->
  <option timestep="0.01" gravity="0 0 -9.81"/>

  <!-- Reference: a larger stack than MuJoCo's default. -->
  <size nstack="300000"/>

  <default>
    <!-- Reference joint defaults: limited hinges with armature 0.1, damping 0.01 and a spring
         of stiffness 8 towards 0; soft limits solimplimit 0 .8 .03, solreflimit .02 1.
         Each leg joint below sets its own damping and stiffness. -->
    <joint limited="true" armature="0.1" damping="0.01" stiffness="8" solimplimit="0 0.8 0.03"
           solreflimit="0.02 1"/>
    <!-- Reference geom defaults: condim 3, friction .4 .1 .1, solimp 0 .8 .01, solref .02 1.
         contype 1 with conaffinity 0: the body parts touch the floor but not each other. -->
    <geom contype="1" conaffinity="0" condim="3" friction="0.4 0.1 0.1" solimp="0 0.8 0.01"
          solref="0.02 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <worldbody>
    <!-- Reference floor: the only geom with conaffinity 1. -->
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 40" conaffinity="1" condim="3"/>

    <body name="torso" pos="0 0 0.7">
      <!-- Planar root: slide in x, slide in z, pitch about y; no limit, armature, damping or
           spring. -->
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" armature="0" damping="0"
             stiffness="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" limited="false" armature="0" damping="0"
             stiffness="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false" armature="0" damping="0"
             stiffness="0"/>
      <geom name="torso" type="capsule" fromto="-0.5 0 0 0.5 0 0" size="0.046"/>
      <geom name="head" type="capsule" pos="0.6 0 0.1" axisangle="0 1 0 0.87" size="0.046 0.15"/>

      <!-- Back leg, hanging from the rear end of the torso. -->
      <body name="bthigh" pos="-0.5 0 0">
        <joint name="bthigh" type="hinge" axis="0 1 0" range="-0.52 1.05" damping="6"
               stiffness="240"/>
        <geom name="bthigh" type="capsule" pos="0.1 0 -0.13" axisangle="0 1 0 -3.8"
              size="0.046 0.145"/>
        <body name="bshin" pos="0.16 0 -0.25">
          <joint name="bshin" type="hinge" axis="0 1 0" range="-0.785 0.785" damping="4.5"
                 stiffness="180"/>
          <geom name="bshin" type="capsule" pos="-0.14 0 -0.07" axisangle="0 1 0 -2.03"
                size="0.046 0.15"/>
          <body name="bfoot" pos="-0.28 0 -0.14">
            <joint name="bfoot" type="hinge" axis="0 1 0" range="-0.4 0.785" damping="3"
                   stiffness="120"/>
            <geom name="bfoot" type="capsule" pos="0.03 0 -0.097" axisangle="0 1 0 -0.27"
                  size="0.046 0.094"/>
          </body>
        </body>
      </body>

      <!-- Front leg, hanging from the front end of the torso. -->
      <body name="fthigh" pos="0.5 0 0">
        <joint name="fthigh" type="hinge" axis="0 1 0" range="-1 0.7" damping="4.5"
               stiffness="180"/>
        <geom name="fthigh" type="capsule" pos="-0.07 0 -0.12" axisangle="0 1 0 0.52"
              size="0.046 0.133"/>
        <body name="fshin" pos="-0.14 0 -0.24">
          <joint name="fshin" type="hinge" axis="0 1 0" range="-1.2 0.87" damping="3"
                 stiffness="120"/>
          <geom name="fshin" type="capsule" pos="0.065 0 -0.09" axisangle="0 1 0 -0.6"
                size="0.046 0.106"/>
          <body name="ffoot" pos="0.13 0 -0.18">
            <joint name="ffoot" type="hinge" axis="0 1 0" range="-0.5 0.5" damping="1.5"
                   stiffness="60"/>
            <geom name="ffoot" type="capsule" pos="0.045 0 -0.07" axisangle="0 1 0 -0.6"
                  size="0.046 0.07"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Reference actuators: torque motors with control in [-1, 1] and gears 120, 90, 60 (back)
       and 120, 60, 30 (front). -->
  <actuator>
    <motor name="bthigh" joint="bthigh" gear="120"/>
    <motor name="bshin" joint="bshin" gear="90"/>
    <motor name="bfoot" joint="bfoot" gear="60"/>
    <motor name="fthigh" joint="fthigh" gear="120"/>
    <motor name="fshin" joint="fshin" gear="60"/>
    <motor name="ffoot" joint="ffoot" gear="30"/>
  </actuator>
</mujoco>
