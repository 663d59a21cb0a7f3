# yaml-language-server: $schema=../schemas/protocol.schema.json
name: superstition
title: Superstition — free water at fixed intervals, whatever the subject does
description: >
  Skinner's (1948) "superstition" experiment, as Touretzky & Saksida (1997, §3.2) discuss it:
  the reinforcer comes at fixed intervals (every 15 steps, as Skinner's hopper came every 15
  seconds) and nothing the subject does changes that. A model that always looks for an
  explanation of its reinforcers may still form predictors for HEAR(pump) from whatever it
  happened to be doing when the pump ran (turning, rearing, going from one corner to another)
  and, with reinforcers this frequent, keep acting on them. The box is that of Table 1 with
  actions that are available anywhere and have no effect on the box; Staddon & Simmelhag (1971)
  reexamined what such behaviour shows. One free-operant session of 3000 steps.
references:
  - "Touretzky, D. S. & Saksida, L. M. (1997). Operant conditioning in skinnerbots. Adaptive Behavior 5(3/4):219-247."
  - "Skinner, B. F. (1948). 'Superstition' in the pigeon. Journal of Experimental Psychology 38:168-172."
  - "Staddon, J. E. R. & Simmelhag, V. L. (1971). The 'superstition' experiment: a reexamination of its implications for the principles of adaptive behavior. Psychological Review 78(1):3-43."
tags: [superstition, fixed-time, free-operant, paper]

subject:
  kind: skinnerbot

box:
  locations: [ne-corner, se-corner, sw-corner, nw-corner, dispenser]
  start: sw-corner
  devices:
    pump:
      states: [off, running]
      at: dispenser
      reverts: {after: 1, to: off}
  stimuli:
    HEAR(pump): pump = running
  actions:
    GOTO(*): always
    TURN(left): always
    TURN(right): always
    REAR(up): always
  reinforcers:
    RECEIVE(water): {primary: true, when: pump = running, delay: 1, at: dispenser, available_for: 3}

stages:
  - name: fixed-time
    description: The pump runs every 15 steps whatever the subject does (a fixed-time 15 schedule); no trials.
    steps: 3000
    free_reinforcement:
      every: 15
      do: [pump := running]
