# gains from: mjlander tune lissajous_wind --profile mjlander --seed 0 --seeds 3 --candidates 16 --rounds 3 --duration 40 --references hover lissajous --refine-spread 0.4 --cycles 1 --set vehicle.mjcf=tests/data/vehicles/hexa_canted.xml --set vehicle.omega_max=200 --set vehicle.rotor_radius=0.45 --set vehicle.area=0.4 --set controller.tilt_feedforward=false
# cost (geometric mean 3D error, hover and lissajous, calm and windy): own gains 10.0000 m -> tuned 0.1101 m
controller:
  gains:
    z:
      kp: 161.81456955949523
      ki: 48.54437086784857
      kd: 144.84133135610645
    x:
      kp: 0.2994462849601528
      ki: 0.5141343002431902
      kd: 0.36273405713230855
    y:
      kp: 0.2994462849601528
      ki: 0.5141343002431902
      kd: 0.36273405713230855
    theta:
      kp: 228.77198938653632
      ki: 0.0
      kd: 86.77190851542136
    phi:
      kp: 226.6524517258721
      ki: 0.0
      kd: 85.96797998774824
    psi:
      kp: 193.3349499581956
      ki: 116.00096997491735
      kd: 81.68313793294585
