#!/usr/bin/env python3
"""Writes naokit's MuJoCo models of the Nao (mjcf/naoV40.xml, mjcf/naoV50.xml) for MuJoCo 2.2.

Run from this folder: python3 make_mjcf.py. The output is deterministic; the .xml files are committed
so that the library and the tests need no Python. The kinematics, masses, centres of mass, inertias and
joint limits are exactly those of make_models.py (the project's URDFs, imported from there); this script
adds what a physics simulator needs and the URDFs do not carry. Everything added is listed here with
its source; docs/simulation.md explains the choices.

Servos (one MuJoCo <general> actuator per motor, driven by src/naomo/host/sim/mujoco_backend.cpp):
  Aldebaran "H25 - Motors" pages (V3.2, V3.3, V4.0; tudelft mirror of the 2010 page):
    RE-max 24 (legs): no-load 8000 rpm, stall torque 59.5 mNm; reductions A 201.3, B 130.85.
    RE-max 17 (head, arms): no-load 11900 rpm, stall 15.1 mNm; reductions A 150.27, B 173.22,
    C 50.61, D 36.24. Joint -> motor/reduction as on those pages (wrist C; hand D is a guess).
  Joint stall torque = stall * reduction (no gear efficiency, as the pages state it), joint no-load
  speed w0 = no-load speed / reduction (matches the URDF velocity limits: 4.16 and 6.40 rad/s legs).
  A voltage-driven DC motor is a torque source clip(kp*e, +-stall) minus the back-EMF damping
  b = stall / w0 (so that the no-load speed is w0). b goes into the actuator's velocity bias, kp =
  b / SERVO_TAU (the servo's first-order time constant, a modelling choice: 20 ms, as the kinematic
  simulation's lag), and the torque is limited to the URDF effort (the joint's rated torque, which the
  motor board's current limit enforces). The backend clips the error at stall/kp each step and scales
  the torque limit with the commanded stiffness.
  Armature (reflected rotor inertia) = rotor inertia * reduction^2 with rotor inertias ESTIMATED
  (maxon's ironless motors of these sizes: about 1.1 g cm^2 for the RE-max 24, 0.2 g cm^2 for the
  RE-max 17; not published for the Nao's motors).
Collision shapes (primitives): sole boxes around the four FSRs (the FSR rectangle extended by about
  25 mm front and back and 8-15 mm at the sides: the published figures give no sole outline), a torso
  box, a head sphere and capsules on the upper arms, forearms, thighs and tibias, sized from the link
  lengths. The robot does not collide with itself.
Sensors: accelerometer and gyro at the inertial board (site imu, position estimated inside the torso),
  one touch sensor per FSR covering that quarter of the sole (MuJoCo sums the normal contact force in
  the site's volume), a joint-position encoder per joint.
Contacts: rubber on carpet, sliding friction 1.0 (estimate). Time step 1 ms, implicit integrator.
Ball scenes (mjcf/nao*_ball.xml, for the kick): the robot model (included unchanged) and the ball of the
  SPL rules of the V3 era (RoboCup SPL rule book 2009: an orange street-hockey ball, about 65 mm in
  diameter, 55 g), a hollow plastic sphere (inertia 2/3 m r^2), 12 cm in front of the robot's centre on
  the right foot's line. Its rolling friction on the carpet (condim 6, 0.002 m) is an ESTIMATE.
"""
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in data/ (it is installed)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_models as mm  # noqa: E402

SERVO_TAU = 0.020  # s
G = 9.80665
RPM = 2.0 * math.pi / 60.0

MOTORS = {  # name: (no-load speed rad/s at the motor, stall torque N m, rotor inertia kg m^2 (estimate))
    'REmax24': (8000 * RPM, 59.5e-3, 1.1e-7),
    'REmax17': (11900 * RPM, 15.1e-3, 0.2e-7),
}
REDUCTION = {'REmax24': {'A': 201.3, 'B': 130.85},
             'REmax17': {'A': 150.27, 'B': 173.22, 'C': 50.61, 'D': 36.24}}
JOINT_MOTOR = {
    'HeadYaw': ('REmax17', 'A'), 'HeadPitch': ('REmax17', 'B'),
    'ShoulderPitch': ('REmax17', 'A'), 'ShoulderRoll': ('REmax17', 'B'),
    'ElbowYaw': ('REmax17', 'A'), 'ElbowRoll': ('REmax17', 'B'),
    'WristYaw': ('REmax17', 'C'), 'Hand': ('REmax17', 'D'),
    'HipYawPitch': ('REmax24', 'A'), 'HipRoll': ('REmax24', 'A'), 'HipPitch': ('REmax24', 'B'),
    'KneePitch': ('REmax24', 'B'), 'AnklePitch': ('REmax24', 'B'), 'AnkleRoll': ('REmax24', 'A'),
}
JOINT_DAMPING = 0.02  # N m s / rad, gear friction when the motor is off (estimate)
FRICTION = '1.0 0.02 0.0001'

# IMU position in the torso frame (m): estimated (the inertial board sits low in the chest).
IMU_POS = (-0.008, 0.006, 0.027)

# The ball (SPL rule book 2009): radius m, mass kg; its start (m, world: x forward of the robot's centre,
# on the right foot's line); sliding, torsional, rolling friction (rolling: an estimate).
BALL_RADIUS = 0.0325
BALL_MASS = 0.055
BALL_POS = (0.12, -0.05)
BALL_FRICTION = '0.8 0.005 0.002'

# Sole box in the ankle frame, left foot (m); the right foot mirrors y.
SOLE_X = (-0.055, 0.100)
SOLE_Y_LEFT = (-0.038, 0.050)
SOLE_THICKNESS = 0.015


def f(x):
    s = '%.9g' % x
    return '0' if s in ('-0', '0') else s


def v(*c):
    return ' '.join(f(x) for x in c)


def eig_sym3(I):
    """Eigenvalues of a symmetric 3x3 matrix (closed form)."""
    a, b, c = I[0][0], I[1][1], I[2][2]
    d, e, g = I[0][1], I[1][2], I[0][2]
    p1 = d * d + e * e + g * g
    q = (a + b + c) / 3.0
    p2 = (a - q) ** 2 + (b - q) ** 2 + (c - q) ** 2 + 2 * p1
    p = math.sqrt(p2 / 6.0)
    if p == 0:
        return [a, b, c]
    B = [[(I[i][j] - (q if i == j else 0)) / p for j in range(3)] for i in range(3)]
    detB = (B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) - B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0]) +
            B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0]))
    r = max(-1.0, min(1.0, detB / 2.0))
    phi = math.acos(r) / 3.0
    e1 = q + 2 * p * math.cos(phi)
    e3 = q + 2 * p * math.cos(phi + 2 * math.pi / 3)
    return [e1, 3 * q - e1 - e3, e3]


def inertia_ok(ixx, ixy, ixz, iyy, iyz, izz):
    ev = sorted(eig_sym3([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]))
    return ev[0] > 0 and ev[0] + ev[1] >= ev[2] * (1 - 1e-9), ev


def model(version):
    L = {k: x / 1000.0 for k, x in mm.LINKS[version].items()}
    lim = mm.LIMITS[version]
    speed = mm.SPEED_V32 if version == 'V32' else mm.SPEED
    masses = mm.MASSES[version]
    notes = []  # inertias that had to be corrected (none for V40 and V50)
    out = []
    w = out.append
    ind = [0]

    def line(s):
        w('  ' * ind[0] + s)

    def inertial(name):
        m, c, I = masses[name]
        ok, ev = inertia_ok(*I)
        ixx, ixy, ixz, iyy, iyz, izz = I
        if not ok:
            # Not a physical rigid body (MuJoCo rejects it): raise the diagonal just enough.
            need = max(0.0, ev[2] - ev[0] - ev[1]) + 1e-9
            ixx, iyy, izz = ixx + need, iyy + need, izz + need
            notes.append('%s: inertia violates the triangle inequality; diagonal raised by %.3g kg m^2' % (name, need))
        line('<inertial pos="%s" mass="%s" fullinertia="%s"/>' % (v(*c), f(m), v(ixx, iyy, izz, ixy, ixz, iyz)))

    def joint(name, axis):
        lo, hi = lim[name]
        fam = name[1:] if name[0] in 'LR' else name
        motor, red = JOINT_MOTOR[fam]
        n = REDUCTION[motor][red]
        rotor = MOTORS[motor][2]
        line('<joint name="%s" axis="%s" range="%s" armature="%s"/>' %
             (name, v(*axis), v(lo * mm.DEG, hi * mm.DEG), f(rotor * n * n)))

    actuators = []

    def actuator(name):
        fam = name[1:] if name[0] in 'LR' else name
        motor, red = JOINT_MOTOR[fam]
        n = REDUCTION[motor][red]
        w0m, stallm, _ = MOTORS[motor]
        stall = stallm * n
        w0 = w0m / n
        b = stall / w0
        kp = b / SERVO_TAU
        _, effort = speed[fam]
        actuators.append('<general name="%s" joint="%s" gainprm="%s" biastype="affine" biasprm="0 %s %s" '
                         'forcelimited="true" forcerange="%s" user="%s"/>' %
                         (name, name, f(kp), f(-kp), f(-b), v(-effort, effort), v(stall, w0)))

    def begin(name, pos):
        line('<body name="%s" pos="%s">' % (name, v(*pos)))
        ind[0] += 1

    def end():
        ind[0] -= 1
        line('</body>')

    w('<?xml version="1.0"?>')
    w('<!-- Generated by make_mjcf.py from make_models.py\'s published Nao figures (%s); do not edit by hand. -->'
      % version)
    w('<mujoco model="naokit_nao%s">' % version)
    ind[0] = 1
    line('<compiler angle="radian"/>')
    line('<option timestep="0.001" integrator="implicit" gravity="0 0 %s"/>' % f(-G))
    line('<size nuser_actuator="2"/>')
    line('<default>')
    line('  <joint type="hinge" limited="true" damping="%s"/>' % f(JOINT_DAMPING))
    line('  <geom contype="1" conaffinity="0" condim="3" friction="%s" density="0" rgba="0.8 0.8 0.85 1"/>' % FRICTION)
    line('  <site size="0.005" rgba="1 0 0 1"/>')
    line('</default>')
    line('<worldbody>')
    ind[0] += 1
    line('<geom name="floor" type="plane" size="20 20 0.1" contype="0" conaffinity="1" condim="3" friction="%s" '
         'rgba="0.2 0.5 0.2 1"/>' % FRICTION)
    line('<light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>')
    # The torso frame sits 85 mm above the hips; in the stand pose the torso is about 0.33 m up.
    begin('torso', (0, 0, 0.335))
    line('<freejoint name="root"/>')
    inertial('torso')
    line('<geom name="torso_box" type="box" pos="-0.01 0 0.035" size="0.05 0.06 0.085"/>')
    line('<site name="imu" pos="%s"/>' % v(*IMU_POS))
    # Head.
    begin('Neck', (0, 0, L['NeckOffsetZ']))
    joint('HeadYaw', (0, 0, 1))
    inertial('Neck')
    begin('Head', (0, 0, 0))
    joint('HeadPitch', (0, 1, 0))
    inertial('Head')
    line('<geom name="head" type="sphere" pos="0 0 0.055" size="0.065"/>')
    for cam, (x, y, z, wy) in mm.CAMERAS[mm.CAMERA_OF[version]].items():
        line('<site name="%s" pos="%s" euler="0 %s 0"/>' % (cam, v(x / 1000.0, y / 1000.0, z / 1000.0), f(wy)))
    end()
    end()
    actuator('HeadYaw')
    actuator('HeadPitch')
    # Arms.
    for s, sy, lo in (('L', 1, 'l'), ('R', -1, 'r')):
        begin(s + 'Shoulder', (0, sy * L['ShoulderOffsetY'], L['ShoulderOffsetZ']))
        joint(s + 'ShoulderPitch', (0, 1, 0))
        inertial(s + 'Shoulder')
        begin(s + 'Bicep', (0, 0, 0))
        joint(s + 'ShoulderRoll', (0, 0, 1))
        inertial(s + 'Bicep')
        line('<geom name="%s_upperarm" type="capsule" fromto="0.015 0 0 %s" size="0.025"/>' %
             (s, v(L['UpperArmLength'] - 0.015, sy * L['ElbowOffsetY'], 0)))
        begin(s + 'Elbow', (L['UpperArmLength'], sy * L['ElbowOffsetY'], 0))
        joint(s + 'ElbowYaw', (1, 0, 0))
        inertial(s + 'Elbow')
        begin(s + 'ForeArm', (0, 0, 0))
        joint(s + 'ElbowRoll', (0, 0, 1))
        inertial(s + 'ForeArm')
        line('<geom name="%s_forearm" type="capsule" fromto="0.01 0 0 %s" size="0.022"/>' %
             (s, v(L['LowerArmLength'], 0, 0)))
        begin(lo + '_wrist', (L['LowerArmLength'], 0, 0))
        joint(s + 'WristYaw', (1, 0, 0))
        inertial(lo + '_wrist')
        line('<geom name="%s_hand" type="capsule" fromto="0.005 0 0 %s" size="0.02"/>' %
             (s, v(L['HandOffsetX'], 0, -L['HandOffsetZ'])))
        begin(lo + '_gripper', (L['HandOffsetX'], 0, -L['HandOffsetZ']))
        joint(s + 'Hand', (1, 0, 0))
        inertial(lo + '_gripper')
        end()
        end()
        end()
        end()
        end()
        end()
        for n in ('ShoulderPitch', 'ShoulderRoll', 'ElbowYaw', 'ElbowRoll', 'WristYaw', 'Hand'):
            actuator(s + n)
    # Legs. The two HipYawPitch joints are one motor: the right joint follows the left through an
    # equality constraint, and only the left has an actuator.
    r = math.sqrt(0.5)
    for s, sy, lo in (('L', 1, 'l'), ('R', -1, 'r')):
        begin(s + 'Pelvis', (0, sy * L['HipOffsetY'], -L['HipOffsetZ']))
        joint(s + 'HipYawPitch', (0, r, -sy * r))
        inertial(s + 'Pelvis')
        begin(s + 'Hip', (0, 0, 0))
        joint(s + 'HipRoll', (1, 0, 0))
        inertial(s + 'Hip')
        begin(s + 'Thigh', (0, 0, 0))
        joint(s + 'HipPitch', (0, 1, 0))
        inertial(s + 'Thigh')
        line('<geom name="%s_thigh" type="capsule" fromto="0 0 -0.015 0 0 %s" size="0.035"/>' %
             (s, f(-L['ThighLength'] + 0.015)))
        begin(s + 'Tibia', (0, 0, -L['ThighLength']))
        joint(s + 'KneePitch', (0, 1, 0))
        inertial(s + 'Tibia')
        line('<geom name="%s_tibia" type="capsule" fromto="0.01 0 -0.01 0 0 %s" size="0.03"/>' %
             (s, f(-L['TibiaLength'] + 0.025)))
        begin(s + 'AnklePitch', (0, 0, -L['TibiaLength']))
        joint(s + 'AnklePitch', (0, 1, 0))
        inertial(s + 'AnklePitch')
        begin(lo + '_ankle', (0, 0, 0))
        joint(s + 'AnkleRoll', (1, 0, 0))
        inertial(lo + '_ankle')
        zs = -L['FootHeight']
        ylo, yhi = SOLE_Y_LEFT if s == 'L' else (-SOLE_Y_LEFT[1], -SOLE_Y_LEFT[0])
        line('<geom name="%s_sole" type="box" pos="%s" size="%s" rgba="0.3 0.3 0.35 1"/>' %
             (s, v((SOLE_X[0] + SOLE_X[1]) / 2, (ylo + yhi) / 2, zs + SOLE_THICKNESS / 2),
              v((SOLE_X[1] - SOLE_X[0]) / 2, (yhi - ylo) / 2, SOLE_THICKNESS / 2)))
        line('<site name="%s_sole" pos="%s"/>' % (lo, v(0, 0, zs)))
        # One touch site per FSR: the quarter of the sole around it (split halfway between the sensors).
        fsr = mm.FSR[s]
        xm = (fsr['FrontLeft'][0] + fsr['RearLeft'][0]) / 2000.0
        ym = (fsr['FrontLeft'][1] + fsr['FrontRight'][1]) / 2000.0
        for name, (x, y) in fsr.items():
            x0, x1 = (xm, SOLE_X[1]) if name.startswith('Front') else (SOLE_X[0], xm)
            y0, y1 = (ym, yhi) if name.endswith('Left') else (ylo, ym)
            line('<site name="%sFsr%s" type="box" pos="%s" size="%s" rgba="0 0 1 0.3"/>' %
                 (s, name, v((x0 + x1) / 2, (y0 + y1) / 2, zs),
                  v((x1 - x0) / 2 + 0.002, (y1 - y0) / 2 + 0.002, 0.006)))
            line('<site name="%sFsr%s_point" pos="%s" size="0.003"/>' % (s, name, v(x / 1000.0, y / 1000.0, zs)))
        for _ in range(6):
            end()
        for n in ('HipYawPitch', 'HipRoll', 'HipPitch', 'KneePitch', 'AnklePitch', 'AnkleRoll'):
            if s == 'R' and n == 'HipYawPitch':
                continue
            actuator(s + n)
    end()  # torso
    ind[0] -= 1
    line('</worldbody>')
    line('<equality>')
    line('  <joint name="HipYawPitch_one_motor" joint1="RHipYawPitch" joint2="LHipYawPitch" polycoef="0 1 0 0 0" '
         'solref="0.004 1"/>')
    line('</equality>')
    line('<actuator>')
    for a in actuators:
        line('  ' + a)
    line('</actuator>')
    line('<sensor>')
    line('  <accelerometer name="accelerometer" site="imu"/>')
    line('  <gyro name="gyro" site="imu"/>')
    for s in 'LR':
        for n in ('FrontLeft', 'FrontRight', 'RearLeft', 'RearRight'):
            line('  <touch name="%sFsr%s" site="%sFsr%s"/>' % (s, n, s, n))
    for j in mm.LIMITS[version]:
        line('  <jointpos name="%s_encoder" joint="%s"/>' % (j, j))
    line('</sensor>')
    ind[0] = 0
    w('</mujoco>')
    return '\n'.join(out) + '\n', notes


def ball_scene(version):
    """The robot (included unchanged) and a ball in front of its right foot, for the kick."""
    i = 2.0 / 3.0 * BALL_MASS * BALL_RADIUS ** 2
    return '\n'.join([
        '<?xml version="1.0"?>',
        '<!-- Generated by make_mjcf.py: nao%s.xml and the SPL ball (2009 rules); do not edit by hand. -->' % version,
        '<mujoco model="naokit_nao%s_ball">' % version,
        '  <include file="nao%s.xml"/>' % version,
        '  <worldbody>',
        '    <body name="ball" pos="%s">' % v(BALL_POS[0], BALL_POS[1], BALL_RADIUS),
        '      <freejoint name="ball"/>',
        '      <inertial pos="0 0 0" mass="%s" diaginertia="%s"/>' % (f(BALL_MASS), v(i, i, i)),
        '      <geom name="ball" type="sphere" size="%s" contype="1" conaffinity="1" condim="6" friction="%s" '
        'rgba="1 0.5 0 1"/>' % (f(BALL_RADIUS), BALL_FRICTION),
        '    </body>',
        '  </worldbody>',
        '</mujoco>',
    ]) + '\n'


if __name__ == '__main__':
    here = os.path.dirname(os.path.abspath(__file__))
    os.makedirs(os.path.join(here, 'mjcf'), exist_ok=True)
    for ver in ('V40', 'V50'):
        text, notes = model(ver)
        for n in notes:
            print('nao%s: %s' % (ver, n))
        with open(os.path.join(here, 'mjcf', 'nao%s.xml' % ver), 'w') as fh:
            fh.write(text)
        with open(os.path.join(here, 'mjcf', 'nao%s_ball.xml' % ver), 'w') as fh:
            fh.write(ball_scene(ver))
