# yaml-language-server: $schema=../schemas/protocol.schema.json
name: extinction
title: Lever pressing, then extinction
description: >
  Shifting reinforcement contingencies at their most dramatic (Touretzky & Saksida 1997,
  §2.1.2): reinforcement of a learned behaviour is discontinued. After magazine training (§3.1
  stage 1), every press of the lever runs the pump (continuous reinforcement), then only every
  second press within a trial does (a fixed ratio of 2, so HEAR(pump) ← PRESS(lever):past &
  PRESS(lever) is the accurate rule, like the paper's match rule). In the last stage the same
  one-press trials as in continuous reinforcement run, but the pump is withheld: pressing no
  longer runs it. Animals press more, and more variably, at first, and eventually stop; the
  skinnerbot's HEAR(pump) predictors turn unreliable, which should trigger its nonstationarity
  reset (§2.1.2).
references:
  - "Touretzky, D. S. & Saksida, L. M. (1997). Operant conditioning in skinnerbots. Adaptive Behavior 5(3/4):219-247."
  - "Skinner, B. F. (1938). The Behavior of Organisms. Appleton-Century-Crofts."
tags: [extinction, nonstationarity, fixed-ratio, free-operant, paper]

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
    description: Every press of the lever runs the pump; each press is a trial (continuous reinforcement).
    trials: 40
    trial: &one-press
      phases:
        lever:
          on:
            PRESS(lever): {do: [pump := running], outcome: correct, next: drink}
          timeout: {after: 200, outcome: omission, next: end}
        drink: &drink
          on:
            RECEIVE(water): {next: end}
          timeout: {after: 4, next: end}
      inter_trial: &iti uniform(9, 12)

  - name: fixed-ratio
    description: >
      The second press of a trial runs the pump (FR 2). The inter-trial interval outlasts
      PRESS's persistence of 8 steps, so PRESS(lever):past marks the second press.
    trials: 40
    trial:
      phases:
        lever:
          on:
            PRESS(lever): {times: 2, do: [pump := running], outcome: correct, next: drink}
          timeout: {after: 200, outcome: omission, next: end}
        drink: *drink
      inter_trial: *iti

  - name: extinction
    description: >
      The one-press trials of continuous reinforcement again, with the pump withheld: pressing
      no longer runs it and no water comes (§2.1.2). A session of 2000 steps.
    steps: 2000
    extinction: {withhold: [pump]}
    trial: *one-press
