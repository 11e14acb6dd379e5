"""The robot side of sacnav: run a policy trained in simulation on the thesis's robot.

- :mod:`sacnav.robot.calibration`: the PWM to wheel-speed polynomial (thesis eq. 5.1), its fit from
  measurements and its inverse for the controller.
- :mod:`sacnav.robot.packet` and :mod:`sacnav.robot.motors`: the I2C command packet to the two
  Arduino Nanos (``hardware/arduino``) and the motor bus behind it, with a fake for tests.
- :mod:`sacnav.robot.lidar`: the RPLIDAR A1 adapter, the device-to-robot angle convention, and a
  replayed recording.
- :mod:`sacnav.robot.exported`: exported policies (ONNX, or numpy ``.npz`` for boards without
  torch) with the env config they were trained in.
- :mod:`sacnav.robot.loop`: the control loop and its safety stops, on a :mod:`~sacnav.robot.clock`,
  with a :mod:`~sacnav.robot.pose` estimator (odometry, or a recording's poses), writing a
  :mod:`~sacnav.robot.steplog`; :mod:`sacnav.robot.config` holds what it is run with.
- :mod:`sacnav.robot.runtime`: the loop wired for the robot or its dry run, and the CLI
  (``python -m sacnav.robot``); :mod:`sacnav.robot.record` makes the recordings it replays.
- :mod:`sacnav.robot.firmware` and :mod:`sacnav.robot.emulator`: the Nanos' sketch built for the
  ATmega328P, and run on emulated boards (simavr) over I2C, alone or under the dry run.

Nothing here imports torch; hardware packages (smbus2, rplidar) are imported only by the real
adapters.
"""
