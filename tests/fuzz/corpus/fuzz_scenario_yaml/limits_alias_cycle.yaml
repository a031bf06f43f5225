name: limits
sumo: { config: follow_leader.sumocfg, ego: ego, seed: 1 }
frames: 12
tracker: &t { seed: *t }
