# A small suite for the robustness gate's test (tests/ci/robustness_gate_test.cpp): one event that
# changes the rhythm (the time constants scaled) and one that does not (a gait switch), 20 seeds.
suite: gate-test
description: The robustness gate's test suite (time constants scaled, gait switch).
defaults: {dt: 0.01, seeds: {first: 1, count: 20}, traced_seeds: 0}
scenarios:
  - name: matsuoka-tau-scaled
    cpg: matsuoka
    gait: tripod
    duration: 600
    events:
      - {at: 300, scale: {tau1: 0.7, tau2: 0.7}, label: "tau x 0.7"}
  - name: matsuoka-gait-switch
    cpg: matsuoka
    gait: tripod
    duration: 600
    events:
      - {at: 300, gait: wave}
