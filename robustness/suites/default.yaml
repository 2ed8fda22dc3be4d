# The project's main job: `gaitgen robustness --out DIR` runs this file.
# Controller-only runs count CPG time units (dt = 0.01 per step, the paper's); a run of 600 units is
# 60000 controller steps. World runs count seconds of walking.
suite: default
description: >-
  Re-convergence of the self-organizing CPG-RBF controller after Van der Pol zeta 3 -> 1 (and back),
  after switching the Matsuoka CPG to the coupled network (and back), after time-constant scaling,
  gait switches, kicks and observation noise; and how often random initialisations reach each gait.
time_limit_s: 120
defaults:
  dt: 0.01
  seeds: {first: 1, count: 20}
  tolerances: {frequency: 0.05, order: 0.15, timing: 0.6, hold_periods: 5}
  thresholds: {min_converged_fraction: 0.8, max_reconvergence_periods: 100, min_reconverged_fraction: 0.8}
scenarios:
  - name: vdp-zeta-3-to-1-and-back
    description: Paper scenario 1. Van der Pol learns at zeta = 3, zeta drops to 1 mid-run, later returns to 3.
    cpg: vdp
    gait: tripod
    duration: 1500
    set: {zeta: 3}
    plot_window: [60, 300]
    events:
      - at: 500
        set: {zeta: 1}
        label: "zeta 3 -> 1"
        # The plain preset re-converges here in 4 of 20 runs (the pivot stranded on a point of the zeta = 3
        # cycle that the zeta = 1 cycle does not pass); the default (robust) in 20 of 20.
      - {at: 1000, set: {zeta: 3}, label: "zeta 1 -> 3"}
  - name: matsuoka-to-coupled-network
    description: Paper scenario 2. Matsuoka learns alone, then is coupled to four other Matsuoka oscillators; later decoupled.
    cpg: matsuoka
    gait: tripod
    duration: 900
    plot_window: [20, 150]
    events:
      - {at: 300, switch_cpg: coupled-matsuoka, label: "switch to the coupled network"}
      - {at: 600, switch_cpg: matsuoka, label: "back to the lone oscillator"}
  - name: matsuoka-time-constants-scaled
    description: Matsuoka tau1 and tau2 scaled by 0.7 (faster rhythm), then back by 1/0.7.
    cpg: matsuoka
    gait: wave
    duration: 900
    plot_window: [20, 150]
    events:
      - {at: 300, scale: {tau1: 0.7, tau2: 0.7}, label: "tau x 0.7"}
      - {at: 600, scale: {tau1: 1.4285714285714286, tau2: 1.4285714285714286}, label: "tau x 1/0.7"}
  - name: matsuoka-gait-switch
    description: Tripod learned, then the gait's phase offset switches to wave and to transition.
    cpg: matsuoka
    gait: tripod
    duration: 900
    plot_window: [20, 150]
    events:
      - {at: 300, gait: wave}
      - {at: 600, gait: transition}
  - name: matsuoka-kick-and-noise
    description: A kick of the CPG state in a random direction, then observation noise (sigma 0.02) on the learner's input.
    cpg: matsuoka
    gait: tripod
    duration: 900
    plot_window: [20, 150]
    events:
      - {at: 300, kick: {magnitude: 0.5}, label: "kick of norm 0.5"}
      - {at: 600, noise: {sigma: 0.02}, label: "noise sigma 0.02"}
  - name: reach-matsuoka-tripod
    description: Random initialisations (centres, phases and CPG state) of Matsuoka, tripod gait.
    cpg: matsuoka
    gait: tripod
    duration: 500
    seeds: {first: 101, count: 50}
    random_cpg_state: 0.5
    traced_seeds: 1
  - name: reach-matsuoka-transition
    description: Random initialisations of Matsuoka, transition gait.
    cpg: matsuoka
    gait: transition
    duration: 500
    seeds: {first: 101, count: 50}
    random_cpg_state: 0.5
    # The plain preset: 36 of 50 (a learned output with a side peak, issue 10); the default: 50 of 50.
  - name: reach-matsuoka-wave
    description: Random initialisations of Matsuoka, wave gait.
    cpg: matsuoka
    gait: wave
    duration: 500
    seeds: {first: 101, count: 50}
    random_cpg_state: 0.5
    # The plain preset: 36 of 50 (a learned output with a side peak, issue 10); the default: 50 of 50.
  - name: reach-vdp-tripod
    description: Random initialisations of Van der Pol (zeta 3), tripod gait.
    cpg: vdp
    gait: tripod
    duration: 800
    seeds: {first: 101, count: 50}
    random_cpg_state: 0.5
  - name: reach-coupled-tripod
    description: Random initialisations of the coupled Matsuoka network, tripod gait.
    cpg: coupled-matsuoka
    gait: tripod
    duration: 500
    seeds: {first: 101, count: 50}
    random_cpg_state: 0.5
  - name: reach-vdp-transition
    description: Random initialisations of Van der Pol (zeta 3), transition gait.
    cpg: vdp
    gait: transition
    duration: 800
    seeds: {first: 101, count: 50}
    random_cpg_state: 0.5
    traced_seeds: 0
  - name: reach-vdp-wave
    description: Random initialisations of Van der Pol (zeta 3), wave gait.
    cpg: vdp
    gait: wave
    duration: 800
    seeds: {first: 101, count: 50}
    random_cpg_state: 0.5
    traced_seeds: 0
  - name: reach-coupled-transition
    description: Random initialisations of the coupled Matsuoka network, transition gait.
    cpg: coupled-matsuoka
    gait: transition
    duration: 500
    seeds: {first: 101, count: 50}
    random_cpg_state: 0.5
    traced_seeds: 0
  - name: reach-coupled-wave
    description: Random initialisations of the coupled Matsuoka network, wave gait.
    cpg: coupled-matsuoka
    gait: wave
    duration: 500
    seeds: {first: 101, count: 50}
    random_cpg_state: 0.5
    traced_seeds: 0
  - name: world-matsuoka-tripod-disturbances
    description: >-
      The hexapod in Bullet, Matsuoka CPG, tripod, learned first (20000 steps standing), then
      walking: a sideways push, lower friction, rough terrain and a disabled leg.
    cpg: matsuoka
    gait: tripod
    mode: world
    duration: 100
    seeds: [1, 2, 3, 4, 5]
    plot_window: [8, 16]
    thresholds: {max_reconvergence_periods: 20}
    events:
      - {at: 20, push: {force: [0, 15, 0], duration: 0.3}, label: "push 15 N sideways for 0.3 s"}
      - {at: 40, friction: 0.4, label: "friction 0.9 -> 0.4"}
      - {at: 60, terrain: {roughness: 0.01, seed: 7}, label: "rough terrain 1 cm"}
      - {at: 80, disable_leg: 4, label: "middle-left leg (paper leg 5) limp"}
  # The hexapod perturbed through its CPG: each world run with events is paired with a control run
  # (the same seed and learned start, no events) in the same process; the report gives, per event,
  # re-convergence, ICR violations per gait cycle from the real foot contacts (during recovery and
  # after re-convergence), distance lost against the control, speed before and after, and falls.
  # Windows of 20 s hold at least 18 gait periods at every rhythm reached (the controller's goal is
  # re-convergence within 15 periods, held for 5). Coupling 0.25, not 0.3: at 0.3 the ring stops
  # oscillating (controller-only too: no period is measured after the change).
  - name: world-vdp-zeta-3-to-1-and-back
    description: The hexapod walking on Van der Pol (learned at zeta 3); zeta drops to 1 mid-walk, later returns to 3.
    cpg: vdp
    gait: tripod
    mode: world
    duration: 60
    seeds: {first: 1, count: 5}
    set: {zeta: 3}
    plot_window: [8, 20]
    thresholds: {max_reconvergence_periods: 20}
    events:
      - {at: 20, set: {zeta: 1}, label: "zeta 3 -> 1"}
      - {at: 40, set: {zeta: 3}, label: "zeta 1 -> 3"}
  - name: world-matsuoka-to-coupled-network
    description: The hexapod walking on the lone Matsuoka oscillator, coupled to the four-oscillator network mid-walk, later decoupled.
    cpg: matsuoka
    gait: tripod
    mode: world
    duration: 60
    seeds: {first: 1, count: 5}
    plot_window: [8, 20]
    thresholds: {max_reconvergence_periods: 20}
    events:
      - {at: 20, switch_cpg: coupled-matsuoka, label: "switch to the coupled network"}
      - {at: 40, switch_cpg: matsuoka, label: "back to the lone oscillator"}
  - name: world-coupled-coupling-strength
    description: The hexapod walking on the coupled Matsuoka network; the coupling strength changes 0.1 -> 0.25 mid-walk, later back.
    cpg: coupled-matsuoka
    gait: tripod
    mode: world
    duration: 60
    seeds: {first: 1, count: 5}
    plot_window: [8, 20]
    thresholds: {max_reconvergence_periods: 20}
    events:
      - {at: 20, set: {coupling: 0.25}, label: "coupling 0.1 -> 0.25"}
      - {at: 40, set: {coupling: 0.1}, label: "coupling 0.25 -> 0.1"}
  - name: world-matsuoka-time-constants-scaled
    description: The hexapod walking on Matsuoka; tau1 and tau2 scaled by 0.7 (faster rhythm) mid-walk, later back by 1/0.7.
    cpg: matsuoka
    gait: tripod
    mode: world
    duration: 60
    seeds: {first: 1, count: 5}
    plot_window: [8, 20]
    thresholds: {max_reconvergence_periods: 20}
    events:
      - {at: 20, scale: {tau1: 0.7, tau2: 0.7}, label: "tau x 0.7"}
      - {at: 40, scale: {tau1: 1.4285714285714286, tau2: 1.4285714285714286}, label: "tau x 1/0.7"}
  - name: world-matsuoka-gait-switch
    description: The hexapod walking a learned tripod on Matsuoka; the gait switches to wave mid-walk, later back to tripod.
    cpg: matsuoka
    gait: tripod
    mode: world
    duration: 60
    seeds: {first: 1, count: 5}
    plot_window: [8, 20]
    thresholds: {max_reconvergence_periods: 20}
    events:
      - {at: 20, gait: wave, label: "tripod -> wave"}
      - {at: 40, gait: tripod, label: "wave -> tripod"}
  # Losing a leg, in the world (issue 11): the same loss three ways, side by side. off: the
  # controller keeps its six-leg pattern; told: the event tells the world which leg failed;
  # detect: the world finds it from the joint tracking errors alone. Each run is paired with a
  # control (the same learned start, intact). Targets per run: no fall, and over gait cycles 5..10
  # after the loss at least 60% of the control's distance in the same time. The marks below are the
  # measured misses (gaitgen robustness --out DIR; table "Leg loss" of summary.md): off misses the
  # speed target; told and detect meet it and, with the default (robust) controller, re-converge in
  # 5 of 5 runs (the plain preset: 2 of 5, its lift-off triggers re-learn the new timing slowly).
  - name: world-leg-loss-off
    description: >-
      Side by side with the other two world-leg-loss scenarios: the hexapod walks a tripod; at 10 s the middle-left leg (paper leg 5) goes limp; adapt: off.
    cpg: matsuoka
    gait: tripod
    mode: world
    adapt: off
    duration: 30
    seeds: [1, 2, 3, 4, 5]
    traced_seeds: 1
    plot_window: [6, 14]
    thresholds: {max_reconvergence_periods: 20}
    events:
      - at: 10
        disable_leg: 4
        label: "middle-left leg limp"
        speed_target:
          fraction: 0.6
          cycles: 5
          expect: fail
          reason: >-
            measured: 1/5 (20%) kept at least 60% of the control's speed after 5 gait cycles (lowest 34%); required: every run
        no_fall: true
  - name: world-leg-loss-told
    description: >-
      Side by side with the other two world-leg-loss scenarios: the hexapod walks a tripod; at 10 s the middle-left leg (paper leg 5) goes limp; adapt: told.
    cpg: matsuoka
    gait: tripod
    mode: world
    adapt: told
    duration: 30
    seeds: [1, 2, 3, 4, 5]
    traced_seeds: 1
    plot_window: [6, 14]
    thresholds: {max_reconvergence_periods: 20}
    events:
      - at: 10
        disable_leg: 4
        label: "middle-left leg limp"
        speed_target: {fraction: 0.6, cycles: 5}
        no_fall: true
  - name: world-leg-loss-detect
    description: >-
      Side by side with the other two world-leg-loss scenarios: the hexapod walks a tripod; at 10 s the middle-left leg (paper leg 5) goes limp; adapt: detect.
    cpg: matsuoka
    gait: tripod
    mode: world
    adapt: detect
    duration: 30
    seeds: [1, 2, 3, 4, 5]
    traced_seeds: 1
    plot_window: [6, 14]
    thresholds: {max_reconvergence_periods: 20}
    events:
      - at: 10
        disable_leg: 4
        label: "middle-left leg limp"
        speed_target: {fraction: 0.6, cycles: 5}
        no_fall: true
  # Controller variants side by side (README, "Side by side"): each scenario below runs once per
  # variant of the table in lib/core/include/gaitgen/core/controller_variants.hpp, on the same
  # seeds and timeline; summary.md's "Controller variants side by side" compares them per event.
  # Expected failures are marked per variant (variant_expect), each with its measured figure.
  - name: side-vdp-zeta
    description: Paper scenario 1 (Van der Pol zeta 3 -> 1, later back to 3) for every controller variant.
    cpg: vdp
    gait: tripod
    duration: 1500
    seeds: {first: 1, count: 5}
    set: {zeta: 3}
    plot_window: [60, 300]
    variants: [paper, paper-sine, plain, robust, reference, reference-told]
    events:
      - {at: 500, set: {zeta: 1}, label: "zeta 3 -> 1"}
      - {at: 1000, set: {zeta: 3}, label: "zeta 1 -> 3"}
    variant_expect:
      paper:
        convergence: {expect: fail, reason: "0 of 5 runs reach the gait from the start (0%, threshold 80%): eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.8 rad at the end of the first event's window)"}
        events:
          1: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): never reached the gait: eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.8 rad at the end)"}
          2: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): never reached the gait: eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.9 rad at the end)"}
      paper-sine:
        convergence: {expect: fail, reason: "0 of 5 runs reach the gait from the start (0%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.095 at the end of the first event's window (tolerance 0.05), timing error 0.22 rad"}
        events:
          1: {expect: fail, reason: "3 of 5 runs re-converge within 100 periods (60%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.095 at the end (tolerance 0.05), timing error 0.22 rad"}
          2: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.3 at the end (tolerance 0.05), timing error 0.64 rad"}
      plain:
        events:
          1: {expect: fail, reason: "3 of 5 runs re-converge within 100 periods (60%, threshold 80%): issue 10: the pivot is stranded on a point of the zeta = 3 cycle the zeta = 1 cycle does not pass, and epsilon cannot grow back in useful time"}
      reference:
        events:
          1: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): the hand-set reference keeps the a and centres of the old cycle unless told: median |aT - 1| = 0.26 at the end (tolerance 0.05), timing error 0.0061 rad"}
  - name: side-matsuoka-tau
    description: Matsuoka tau1 and tau2 scaled by 0.7 (faster rhythm), later back by 1/0.7, wave gait, for every controller variant.
    cpg: matsuoka
    gait: wave
    duration: 900
    seeds: {first: 1, count: 5}
    traced_seeds: 0
    variants: [paper, paper-sine, plain, robust, reference, reference-told]
    events:
      - {at: 300, scale: {tau1: 0.7, tau2: 0.7}, label: "tau x 0.7"}
      - {at: 600, scale: {tau1: 1.4285714285714286, tau2: 1.4285714285714286}, label: "tau x 1/0.7"}
    variant_expect:
      paper:
        convergence: {expect: fail, reason: "0 of 5 runs reach the gait from the start (0%, threshold 80%): eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.4 rad at the end of the first event's window)"}
        events:
          1: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): never reached the gait: eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.4 rad at the end)"}
          2: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): never reached the gait: eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.5 rad at the end)"}
      paper-sine:
        convergence: {expect: fail, reason: "2 of 5 runs reach the gait from the start (40%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.098 at the end of the first event's window (tolerance 0.05), timing error 1.3 rad"}
        events:
          2: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.1 at the end (tolerance 0.05), timing error 1.2 rad"}
      plain:
        events:
          2: {expect: fail, reason: "3 of 5 runs re-converge within 100 periods (60%, threshold 80%): issue 10: slow or partial recovery after tau scaling, as in matsuoka-time-constants-scaled"}
      reference:
        events:
          1: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): the hand-set reference keeps the a and centres of the old cycle unless told: median |aT - 1| = 0.3 at the end (tolerance 0.05), timing error 0.056 rad"}
  - name: side-matsuoka-network
    description: Paper scenario 2 (Matsuoka coupled to the four-oscillator network, later decoupled) for every controller variant.
    cpg: matsuoka
    gait: transition
    duration: 900
    seeds: {first: 1, count: 5}
    traced_seeds: 0
    variants: [paper, paper-sine, plain, robust, reference, reference-told]
    events:
      - {at: 300, switch_cpg: coupled-matsuoka, label: "switch to the coupled network"}
      - {at: 600, switch_cpg: matsuoka, label: "back to the lone oscillator"}
    variant_expect:
      paper:
        convergence: {expect: fail, reason: "0 of 5 runs reach the gait from the start (0%, threshold 80%): eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.8 rad at the end of the first event's window)"}
        events:
          1: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): never reached the gait: eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.8 rad at the end)"}
          2: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): never reached the gait: eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.5 rad at the end)"}
      paper-sine:
        convergence: {expect: fail, reason: "2 of 5 runs reach the gait from the start (40%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.085 at the end of the first event's window (tolerance 0.05), timing error 0.33 rad"}
        events:
          1: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.085 at the end (tolerance 0.05), timing error 0.33 rad"}
      reference:
        events:
          1: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): the hand-set reference keeps the a and centres of the old cycle unless told: median |aT - 1| = 0.1 at the end (tolerance 0.05), timing error 0.87 rad"}
  - name: side-matsuoka-gait-switch
    description: Tripod learned on Matsuoka, then the gait switches to wave and to transition, for every controller variant.
    cpg: matsuoka
    gait: tripod
    duration: 900
    seeds: {first: 1, count: 5}
    traced_seeds: 0
    variants: [paper, paper-sine, plain, robust, reference, reference-told]
    events:
      - {at: 300, gait: wave, label: "tripod -> wave"}
      - {at: 600, gait: transition, label: "wave -> transition"}
    variant_expect:
      paper:
        convergence: {expect: fail, reason: "0 of 5 runs reach the gait from the start (0%, threshold 80%): eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.8 rad at the end of the first event's window)"}
        events:
          1: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): never reached the gait: eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.8 rad at the end)"}
          2: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): never reached the gait: eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.8 rad at the end)"}
      paper-sine:
        events:
          1: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.1 at the end (tolerance 0.05), timing error 1.3 rad"}
          2: {expect: fail, reason: "0 of 5 runs re-converge within 100 periods (0%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.1 at the end (tolerance 0.05), timing error 1.2 rad"}
  - name: side-reach-matsuoka-wave
    description: Random initialisations (centres, phases and CPG state) of Matsuoka, wave gait, for every controller variant.
    cpg: matsuoka
    gait: wave
    duration: 500
    seeds: {first: 101, count: 10}
    random_cpg_state: 0.5
    traced_seeds: 0
    variants: [paper, paper-sine, plain, robust, reference]
    variant_expect:
      paper:
        convergence: {expect: fail, reason: "0 of 10 runs reach the gait from the start (0%, threshold 80%): eq. 3 as printed repels its fixed points, so the phases never order (median order error 2.8 rad at the end)"}
      paper-sine:
        convergence: {expect: fail, reason: "6 of 10 runs reach the gait from the start (60%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.1 at the end (tolerance 0.05), timing error 0.29 rad"}
  - name: side-world-vdp-zeta
    description: The hexapod walking on Van der Pol (learned at zeta 3); zeta 3 -> 1 mid-walk, later back, for the self-organizing variants.
    cpg: vdp
    gait: tripod
    mode: world
    duration: 60
    seeds: {first: 1, count: 5}
    set: {zeta: 3}
    traced_seeds: 0
    thresholds: {max_reconvergence_periods: 20}
    variants: [paper, paper-sine, plain, robust]
    events:
      - {at: 20, set: {zeta: 1}, label: "zeta 3 -> 1", cycles_lost: {max: 1}, no_fall: true}
      - {at: 40, set: {zeta: 3}, label: "zeta 1 -> 3", cycles_lost: {max: 1}, no_fall: true}
    variant_expect:
      paper:
        convergence: {expect: fail, reason: "0 of 5 runs reach the gait from the start (0%, threshold 80%): eq. 3 as printed repels its fixed points, so the phases never order (median order error 3 rad at the end of the first event's window)"}
        events:
          1: {expect: fail, reason: "0 of 5 runs re-converge within 20 periods (0%, threshold 80%): never reached the gait: eq. 3 as printed repels its fixed points, so the phases never order (median order error 3 rad at the end)", cycles_lost: {expect: fail, reason: "5 of 5 runs without a figure: the paper's controller learned at zeta = 1 does not walk (its target walk covers about 1.5 mm in 20 s), so there is no gait to lose cycles of"}}
          2: {expect: fail, reason: "0 of 5 runs re-converge within 20 periods (0%, threshold 80%): never reached the gait: eq. 3 as printed repels its fixed points, so the phases never order (median order error 3 rad at the end)", cycles_lost: {expect: fail, reason: "median 3.90 gait cycles lost against the target walk over 5 runs (range 1.27 to 16.45); required: at most 1: the phases never order"}}
      paper-sine:
        convergence: {expect: fail, reason: "0 of 5 runs reach the gait from the start (0%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.087 at the end of the first event's window (tolerance 0.05), timing error 0.22 rad"}
        events:
          1: {expect: fail, reason: "3 of 5 runs re-converge within 20 periods (60%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.087 at the end (tolerance 0.05), timing error 0.22 rad", cycles_lost: {expect: fail, reason: "5 of 5 runs without a figure: the paper-sine controller learned at zeta = 1 does not walk its setting (its target walk covers under 2 cm per gait cycle)"}}
          2: {expect: fail, reason: "0 of 5 runs re-converge within 20 periods (0%, threshold 80%): eq. 8 read as printed (s reset while p_sig >= theta) settles a at 1/(T - pulse width) (ControllerVariants.PaperSineIsOffTheFrequencyBecauseOfTheLevelWiseReset): median |aT - 1| = 0.31 at the end (tolerance 0.05), timing error 0.6 rad"}
      plain:
        events:
          1: {expect: fail, reason: "3 of 5 runs re-converge within 20 periods (60%, threshold 80%): issue 10: the pivot is stranded on a point of the zeta = 3 cycle the zeta = 1 cycle does not pass, and epsilon cannot grow back in useful time", cycles_lost: {expect: fail, reason: "median 2.02 gait cycles lost against the target walk over 5 runs (range 1.74 to 20.21); required: at most 1: issue 10, the stranded pivot"}}
          2: {cycles_lost: {expect: fail, reason: "median 1.75 gait cycles lost against the target walk over 5 runs (range -0.20 to 10.19); required: at most 1: issue 10, the plain preset re-adapts slowly"}}
  # Issue 10's world goal on a gait switch: at most one gait cycle of the new gait's travel lost
  # (median, against the walk that learned the new gait; docs/robustness.md), no fall.
  - name: side-world-matsuoka-gait-switch
    description: The hexapod walking a learned tripod on Matsuoka; the gait switches to wave mid-walk, later back, default and robust side by side.
    cpg: matsuoka
    gait: tripod
    mode: world
    duration: 60
    seeds: {first: 1, count: 5}
    traced_seeds: 0
    thresholds: {max_reconvergence_periods: 20}
    variants: [plain, robust]
    events:
      - {at: 20, gait: wave, label: "tripod -> wave", cycles_lost: {max: 1}, no_fall: true}
      - {at: 40, gait: tripod, label: "wave -> tripod", cycles_lost: {max: 1}, no_fall: true}
    variant_expect:
      plain:
        events:
          1: {expect: fail, reason: "2/5 (40%) re-converged within 20 periods; required: 80%: issue 10: eq. 1 moves a centre only while its target is non-zero, so the centres re-place slowly after the switch (robust: learning_rate_relative)"}
          2: {expect: fail, reason: "3/5 (60%) re-converged within 20 periods; required: 80%: issue 10: the centres re-place slowly after the switch (robust: learning_rate_relative)", cycles_lost: {expect: fail, reason: "median 4.28 gait cycles lost against the target walk over 5 runs (range 1.22 to 6.07); required: at most 1: issue 10, the centres re-place slowly (robust: learning_rate_relative)"}}
