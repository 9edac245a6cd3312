# gains from: mjlander tune scenarios/ship_landing.yaml --profile mjlander --seed 0 --seeds 2 --candidates 16 --rounds 3 --duration 40
# cost (geometric mean 3D error, hover and Lissajous, calm and windy): own gains 18.8206 m -> tuned 0.6525 m
controller:
  gains:
    z:
      kp: 41.598787512247675
      ki: 5.537280903822885
      kd: 130.15719258260813
    x:
      kp: 0.04404697587720582
      ki: 0.00017003635180211382
      kd: 0.10848070999983891
    y:
      kp: 0.04404697587720582
      ki: 0.00017003635180211382
      kd: 0.10848070999983891
    theta:
      kp: 16.467268058052376
      ki: 0.0
      kd: 41.26086827174728
    phi:
      kp: 16.467268058052376
      ki: 0.0
      kd: 41.26086827174728
    psi:
      kp: 13.092819219925527
      ki: 2.140601510087421
      kd: 31.0422376495316
