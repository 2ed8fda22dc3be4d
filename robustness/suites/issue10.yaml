# Issue 10's goals, measured: every controller-only scenario of default.yaml, and the beta2 changes
# of nightly.yaml for Matsuoka and the coupled network (each gait), once with the default
# preset and once with the robust preset (suffixes -default, -robust), at the goals' tolerances
# (frequency within 1%, output timing within 0.3 rad, one lift-off per leg per period, 5 periods
# held) and with the goals as thresholds: every random start reaches the gait; at least 99% of
# the runs re-converge after each event within 15 periods. Events run 50 seeds, random starts 50.
# Not every goal is met: each check that fails is marked expect: fail with its figure (README.md,
# "What we found"), so the suite exits 0 and an improvement shows as XPASS (then drop the mark).
#   gaitgen robustness --suite robustness/suites/issue10.yaml --out DIR --jobs 2
suite: issue10
description: 'Issue 10''s goals: the default and robust presets side by side at the goals'' tolerances.'
time_limit_s: 120
defaults:
  dt: 0.01
  seeds: {first: 1, count: 50}
  tolerances: {frequency: 0.01, order: 0.15, timing: 0.3, hold_periods: 5}
  thresholds: {min_converged_fraction: 1.0, max_reconvergence_periods: 15, min_reconverged_fraction: 0.99}
  traced_seeds: 0
scenarios:
- name: vdp-zeta-3-to-1-and-back-default
  description: Paper scenario 1. Van der Pol learns at zeta = 3, zeta drops to 1 mid-run, later returns to 3.
  cpg: vdp
  gait: tripod
  duration: 1500
  set: {zeta: 3}
  events:
  - at: 500
    set: {zeta: 1}
    label: zeta 3 -> 1
    expect: fail
    reason: '12/50 (24%) re-converged within 15 periods; required: 99%'
  - at: 1000
    set: {zeta: 3}
    label: zeta 1 -> 3
    expect: fail
    reason: '44/50 (88%) re-converged within 15 periods; required: 99%'
  preset: default
  seeds: {first: 1, count: 50}
- name: matsuoka-to-coupled-network-default
  description: Paper scenario 2. Matsuoka learns alone, then is coupled to four other Matsuoka oscillators; later
    decoupled.
  cpg: matsuoka
  gait: tripod
  duration: 900
  events:
  - {at: 300, switch_cpg: coupled-matsuoka, label: switch to the coupled network, expect: fail, reason: '0/50 (0%) re-converged within 15 periods; required: 99%'}
  - {at: 600, switch_cpg: matsuoka, label: back to the lone oscillator, expect: fail, reason: '0/50 (0%) re-converged within 15 periods; required: 99%'}
  preset: default
  seeds: {first: 1, count: 50}
- name: matsuoka-time-constants-scaled-default
  description: Matsuoka tau1 and tau2 scaled by 0.7 (faster rhythm), then back by 1/0.7.
  cpg: matsuoka
  gait: wave
  duration: 900
  events:
  - at: 300
    scale: {tau1: 0.7, tau2: 0.7}
    label: tau x 0.7
    expect: fail
    reason: '0/50 (0%) re-converged within 15 periods; required: 99%'
  - at: 600
    scale: {tau1: 1.4285714285714286, tau2: 1.4285714285714286}
    label: tau x 1/0.7
    expect: fail
    reason: '0/50 (0%) re-converged within 15 periods; required: 99%'
  preset: default
  seeds: {first: 1, count: 50}
  thresholds:
    expect: fail
    reason: '41/50 (82%) converged from the start; required: 100%'
- name: matsuoka-gait-switch-default
  description: Tripod learned, then the gait's phase offset switches to wave and to transition.
  cpg: matsuoka
  gait: tripod
  duration: 900
  events:
  - {at: 300, gait: wave, expect: fail, reason: '7/50 (14%) re-converged within 15 periods; required: 99%'}
  - {at: 600, gait: transition, expect: fail, reason: '25/50 (50%) re-converged within 15 periods; required: 99%'}
  preset: default
  seeds: {first: 1, count: 50}
- name: matsuoka-kick-and-noise-default
  description: A kick of the CPG state in a random direction, then observation noise (sigma 0.02) on the learner's
    input.
  cpg: matsuoka
  gait: tripod
  duration: 900
  events:
  - at: 300
    kick: {magnitude: 0.5}
    label: kick of norm 0.5
    expect: fail
    reason: '28/50 (56%) re-converged within 15 periods; required: 99%'
  - at: 600
    noise: {sigma: 0.02}
    label: noise sigma 0.02
    expect: fail
    reason: '34/50 (68%) re-converged within 15 periods; required: 99%'
  preset: default
  seeds: {first: 1, count: 50}
- name: reach-matsuoka-tripod-default
  description: Random initialisations (centres, phases and CPG state) of Matsuoka, tripod gait.
  cpg: matsuoka
  gait: tripod
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: default
- name: reach-matsuoka-transition-default
  description: Random initialisations of Matsuoka, transition gait.
  cpg: matsuoka
  gait: transition
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: default
  thresholds:
    expect: fail
    reason: '31/50 (62%) converged from the start; required: 100%'
- name: reach-matsuoka-wave-default
  description: Random initialisations of Matsuoka, wave gait.
  cpg: matsuoka
  gait: wave
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: default
  thresholds:
    expect: fail
    reason: '31/50 (62%) converged from the start; required: 100%'
- name: reach-vdp-tripod-default
  description: Random initialisations of Van der Pol (zeta 3), tripod gait.
  cpg: vdp
  gait: tripod
  duration: 800
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: default
- name: reach-coupled-tripod-default
  description: Random initialisations of the coupled Matsuoka network, tripod gait.
  cpg: coupled-matsuoka
  gait: tripod
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: default
- name: reach-vdp-transition-default
  description: Random initialisations of Van der Pol (zeta 3), transition gait.
  cpg: vdp
  gait: transition
  duration: 800
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: default
  thresholds:
    expect: fail
    reason: '49/50 (98%) converged from the start; required: 100%'
- name: reach-vdp-wave-default
  description: Random initialisations of Van der Pol (zeta 3), wave gait.
  cpg: vdp
  gait: wave
  duration: 800
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: default
  thresholds:
    expect: fail
    reason: '49/50 (98%) converged from the start; required: 100%'
- name: reach-coupled-transition-default
  description: Random initialisations of the coupled Matsuoka network, transition gait.
  cpg: coupled-matsuoka
  gait: transition
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: default
- name: reach-coupled-wave-default
  description: Random initialisations of the coupled Matsuoka network, wave gait.
  cpg: coupled-matsuoka
  gait: wave
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: default
- name: matsuoka-tripod-beta-default
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: matsuoka
  gait: tripod
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
    expect: fail
    reason: '0/50 (0%) re-converged within 15 periods; required: 99%'
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
    expect: fail
    reason: '0/50 (0%) re-converged within 15 periods; required: 99%'
  preset: default
  seeds: {first: 1, count: 50}
- name: matsuoka-transition-beta-default
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: matsuoka
  gait: transition
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
    expect: fail
    reason: '0/50 (0%) re-converged within 15 periods; required: 99%'
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
    expect: fail
    reason: '0/50 (0%) re-converged within 15 periods; required: 99%'
  preset: default
  seeds: {first: 1, count: 50}
  thresholds:
    expect: fail
    reason: '41/50 (82%) converged from the start; required: 100%'
- name: matsuoka-wave-beta-default
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: matsuoka
  gait: wave
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
    expect: fail
    reason: '0/50 (0%) re-converged within 15 periods; required: 99%'
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
    expect: fail
    reason: '0/50 (0%) re-converged within 15 periods; required: 99%'
  preset: default
  seeds: {first: 1, count: 50}
  thresholds:
    expect: fail
    reason: '41/50 (82%) converged from the start; required: 100%'
- name: coupled-tripod-beta-default
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: coupled-matsuoka
  gait: tripod
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
  preset: default
  seeds: {first: 1, count: 50}
- name: coupled-transition-beta-default
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: coupled-matsuoka
  gait: transition
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
    expect: fail
    reason: '45/50 (90%) re-converged within 15 periods; required: 99%'
  preset: default
  seeds: {first: 1, count: 50}
- name: coupled-wave-beta-default
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: coupled-matsuoka
  gait: wave
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
    expect: fail
    reason: '45/50 (90%) re-converged within 15 periods; required: 99%'
  preset: default
  seeds: {first: 1, count: 50}
- name: vdp-zeta-3-to-1-and-back-robust
  description: Paper scenario 1. Van der Pol learns at zeta = 3, zeta drops to 1 mid-run, later returns to 3.
  cpg: vdp
  gait: tripod
  duration: 1500
  set: {zeta: 3}
  events:
  - at: 500
    set: {zeta: 1}
    label: zeta 3 -> 1
  - at: 1000
    set: {zeta: 3}
    label: zeta 1 -> 3
  preset: robust
  seeds: {first: 1, count: 50}
- name: matsuoka-to-coupled-network-robust
  description: Paper scenario 2. Matsuoka learns alone, then is coupled to four other Matsuoka oscillators; later
    decoupled.
  cpg: matsuoka
  gait: tripod
  duration: 900
  events:
  - {at: 300, switch_cpg: coupled-matsuoka, label: switch to the coupled network}
  - {at: 600, switch_cpg: matsuoka, label: back to the lone oscillator}
  preset: robust
  seeds: {first: 1, count: 50}
- name: matsuoka-time-constants-scaled-robust
  description: Matsuoka tau1 and tau2 scaled by 0.7 (faster rhythm), then back by 1/0.7.
  cpg: matsuoka
  gait: wave
  duration: 900
  events:
  - at: 300
    scale: {tau1: 0.7, tau2: 0.7}
    label: tau x 0.7
  - at: 600
    scale: {tau1: 1.4285714285714286, tau2: 1.4285714285714286}
    label: tau x 1/0.7
  preset: robust
  seeds: {first: 1, count: 50}
- name: matsuoka-gait-switch-robust
  description: Tripod learned, then the gait's phase offset switches to wave and to transition.
  cpg: matsuoka
  gait: tripod
  duration: 900
  events:
  - {at: 300, gait: wave}
  - {at: 600, gait: transition}
  preset: robust
  seeds: {first: 1, count: 50}
- name: matsuoka-kick-and-noise-robust
  description: A kick of the CPG state in a random direction, then observation noise (sigma 0.02) on the learner's
    input.
  cpg: matsuoka
  gait: tripod
  duration: 900
  events:
  - at: 300
    kick: {magnitude: 0.5}
    label: kick of norm 0.5
  - at: 600
    noise: {sigma: 0.02}
    label: noise sigma 0.02
  preset: robust
  seeds: {first: 1, count: 50}
- name: reach-matsuoka-tripod-robust
  description: Random initialisations (centres, phases and CPG state) of Matsuoka, tripod gait.
  cpg: matsuoka
  gait: tripod
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: robust
- name: reach-matsuoka-transition-robust
  description: Random initialisations of Matsuoka, transition gait.
  cpg: matsuoka
  gait: transition
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: robust
- name: reach-matsuoka-wave-robust
  description: Random initialisations of Matsuoka, wave gait.
  cpg: matsuoka
  gait: wave
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: robust
- name: reach-vdp-tripod-robust
  description: Random initialisations of Van der Pol (zeta 3), tripod gait.
  cpg: vdp
  gait: tripod
  duration: 800
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: robust
- name: reach-coupled-tripod-robust
  description: Random initialisations of the coupled Matsuoka network, tripod gait.
  cpg: coupled-matsuoka
  gait: tripod
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: robust
- name: reach-vdp-transition-robust
  description: Random initialisations of Van der Pol (zeta 3), transition gait.
  cpg: vdp
  gait: transition
  duration: 800
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: robust
- name: reach-vdp-wave-robust
  description: Random initialisations of Van der Pol (zeta 3), wave gait.
  cpg: vdp
  gait: wave
  duration: 800
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: robust
- name: reach-coupled-transition-robust
  description: Random initialisations of the coupled Matsuoka network, transition gait.
  cpg: coupled-matsuoka
  gait: transition
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: robust
- name: reach-coupled-wave-robust
  description: Random initialisations of the coupled Matsuoka network, wave gait.
  cpg: coupled-matsuoka
  gait: wave
  duration: 500
  seeds: {first: 101, count: 50}
  random_cpg_state: 0.5
  preset: robust
- name: matsuoka-tripod-beta-robust
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: matsuoka
  gait: tripod
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
  preset: robust
  seeds: {first: 1, count: 50}
- name: matsuoka-transition-beta-robust
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: matsuoka
  gait: transition
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
  preset: robust
  seeds: {first: 1, count: 50}
- name: matsuoka-wave-beta-robust
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: matsuoka
  gait: wave
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
  preset: robust
  seeds: {first: 1, count: 50}
- name: coupled-tripod-beta-robust
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: coupled-matsuoka
  gait: tripod
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
  preset: robust
  seeds: {first: 1, count: 50}
- name: coupled-transition-beta-robust
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: coupled-matsuoka
  gait: transition
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
  preset: robust
  seeds: {first: 1, count: 50}
- name: coupled-wave-beta-robust
  description: Matsuoka beta2 (self-adaptation weight) 2.5 -> 2.0, later back to 2.5 (on the coupled network oscillator 0's).
  cpg: coupled-matsuoka
  gait: wave
  duration: 900
  events:
  - at: 300
    set: {beta2: 2.0}
    label: beta2 2.5 -> 2.0
  - at: 600
    set: {beta2: 2.5}
    label: beta2 2.0 -> 2.5
  preset: robust
  seeds: {first: 1, count: 50}
