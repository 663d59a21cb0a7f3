# yaml-language-server: $schema=../schemas/protocol.schema.json
name: extinction
title: Lever pressing, then extinction
description: >
  Shifting reinforcement contingencies at their most dramatic (Touretzky & Saksida 1997,
  §2.1.2): reinforcement of a learned behaviour is discontinued. After magazine training (§3.1
  stage 1), every press of the lever runs the pump (continuous reinforcement, CRF, a free-operant
  stage), so HEAR(pump) ← PRESS(lever) is learned at a reward rate near 1.0 (§2.4). In the last
  stage the same CRF schedule runs with the pump withheld: pressing no longer runs it and no
  water comes. Animals press more, and more variably, at first, and eventually stop; the
  skinnerbot's established HEAR(pump) predictors turn unreliable, which triggers its
  nonstationarity reset (§2.1.2). Changed in issue 13 §4 (docs/experiments.md): the reinforced
  stages were one-press trials with a drink phase and an inter-trial interval, where presses ran
  no pump, so HEAR(pump) ← PRESS(lever) was right about a third of the time, no pump predictor
  was ever established and the reset never fired; and a fixed-ratio 2 stage came last, whose
  PRESS(lever):past & PRESS(lever) was wrong on every press of the interval and the drink phase.
  Now every press runs the pump until extinction, and extinction follows CRF directly, as in the
  classical procedure (Skinner 1938).
references:
  - "Touretzky, D. S. & Saksida, L. M. (1997). Operant conditioning in skinnerbots. Adaptive Behavior 5(3/4):219-247."
  - "Skinner, B. F. (1938). The Behavior of Organisms. Appleton-Century-Crofts."
tags: [extinction, nonstationarity, free-operant, paper]

subject:
  kind: skinnerbot

box:
  locations: [lever-loc, dispenser, rear-wall]
  start: rear-wall
  devices:
    pump:
      states: [off, running]
      at: dispenser
      reverts: {after: 1, to: off}
  stimuli:
    HEAR(pump): pump = running
  actions:
    GOTO(*): always
    PRESS(lever): AT(lever-loc)
  reinforcers:
    RECEIVE(water): {primary: true, when: pump = running, delay: 1, at: dispenser, available_for: 3}

stages:
  - name: magazine
    description: Free pumps 5 to 15 steps apart, whatever the subject does (§3.1, stage 1).
    steps: 500
    free_reinforcement:
      every: uniform(5, 15)
      do: [pump := running]

  - name: continuous
    description: >
      Continuous reinforcement (CRF): every press of the lever runs the pump, wherever the
      subject then is (§2.4).
    steps: 600
    schedule: {PRESS(lever): CRF, reinforce: [pump := running]}

  - name: extinction
    description: >
      The CRF schedule again, with the pump withheld: pressing no longer runs it and no water
      comes (§2.1.2). A session of 2000 steps.
    steps: 2000
    schedule: {PRESS(lever): CRF, reinforce: [pump := running]}
    extinction: {withhold: [pump]}
