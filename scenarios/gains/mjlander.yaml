# gains from: mjlander tune scenarios/lissajous_wind.yaml --profile mjlander --seed 0 --seeds 3 --candidates 16 --rounds 3 --duration 40
# cost (geometric mean 3D error, hover and Lissajous, calm and windy): own gains 0.1180 m -> tuned 0.0167 m
controller:
  gains:
    z:
      kp: 480.8003410589376
      ki: 144.24010231768128
      kd: 430.36768388612023
    x:
      kp: 0.422609981927011
      ki: 0.207740563830057
      kd: 0.33437528274453293
    y:
      kp: 0.422609981927011
      ki: 0.207740563830057
      kd: 0.33437528274453293
    theta:
      kp: 2.907659095887854
      ki: 0.0
      kd: 1.1028584802160104
    phi:
      kp: 2.9076590958878543
      ki: 0.0
      kd: 1.1028584802160109
    psi:
      kp: 0.14158548438363883
      ki: 0.0849512906301833
      kd: 0.05981922385327861
