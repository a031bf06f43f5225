# Paper Fig. 10:r.
name: cut_in
sumo: { generator: lane_change, seed: 0 }
parameters: { ego_speÎonds: 0.075-0.100 ovar seeds 1-5" }
panel_frames: [40, 100999999999999999999999999999999999999999999999999999999999999999, 160]
