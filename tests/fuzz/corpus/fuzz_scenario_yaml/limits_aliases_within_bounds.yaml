name: limits
sumo: { config: follow_leader.sumocfg, ego: ego, seed: 1 }
frames: 12
tracker: &t { seed: 3 }
stereo: { }
checks:
  - &c { metric: particles.max, max: 100000 }
