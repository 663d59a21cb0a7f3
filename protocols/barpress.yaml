# yaml-language-server: $schema=../schemas/protocol.schema.json
name: barpress
title: Bar pressing for water, after magazine training
description: >
  The rat of Touretzky & Saksida (1997, §2.2-§2.5) that learns to press a bar for water. The box
  of Table 1: four corners and the water dispenser in the middle of the north wall, with the bar
  in the northeast corner, where alone PRESS(bar) can be done. Stage 1 is magazine training: the
  pump runs at random times whatever the subject does, so that RECEIVE(water) ← HEAR(pump) &
  GOTO(dispenser) is learned (§2.3) and HEAR(pump) becomes a conditioned reinforcer (§2.4).
  Stage 2: the trainer stops the free pumps and only bar presses run the pump; each press is a
  trial, correct if the water is then collected. The subject should learn HEAR(pump) ← PRESS(bar)
  and, since PRESS(bar) is not available at the dispenser, CAN(PRESS(bar)) ← AT(ne-corner):fut,
  and then shuttle between the bar and the dispenser (§2.5), back to magazine training if it
  stops drinking. Magazine training's end changed in issue 13 §4: see the note at the end of the file.
references:
  - "Touretzky, D. S. & Saksida, L. M. (1997). Operant conditioning in skinnerbots. Adaptive Behavior 5(3/4):219-247."
  - "Skinner, B. F. (1938). The Behavior of Organisms. Appleton-Century-Crofts."
tags: [magazine-training, conditioned-reinforcer, free-operant, can-goal, paper]

subject:
  kind: skinnerbot
  persistence: {AT: 2, GOTO: 2, HEAR: 6, PRESS: 8}  # the paper's values (§2.2), stated
  exploration: 0.1

box:
  locations: [ne-corner, se-corner, sw-corner, nw-corner, dispenser]
  start: sw-corner
  devices:
    pump:
      states: [off, running]
      at: dispenser
      reverts: {after: 1, to: off}
      description: The water pump on the north wall; it runs for one step.
  stimuli:
    HEAR(pump): pump = running
  actions:
    GOTO(*): always
    PRESS(bar): AT(ne-corner)
  reinforcers:
    RECEIVE(water): {primary: true, when: pump = running, delay: 1, at: dispenser, available_for: 3}

stages:
  - name: magazine
    description: >
      Free pumps at random times, 5 to 15 steps apart, whatever the subject does; pressing the
      bar does nothing yet (§2.3, §2.4).
    steps: 600
    free_reinforcement:
      every: uniform(5, 15)
      do: [pump := running]
    criterion: {reinforcers: 30}  # or after 600 steps; issue 13 §4, see the note at the end

  - name: bar-press
    description: >
      No more free pumps: only a press of the bar runs the pump (§2.4). Each press is a trial, correct when the
      water is collected, incorrect when it is left. The stage ends once 18 of the last 20 presses were followed
      by drinking; if fewer than 3 of the last 10 were, the subject has lost the magazine habit: back to stage 1.
    trials: 150
    steps: 6000
    criterion: {accuracy: 0.9, window: 20}
    regress: {to: magazine, accuracy_below: 0.3, window: 10}
    trial:
      phases:
        bar:
          on:
            PRESS(bar): {do: [pump := running], next: drink}
          timeout: {after: 300, outcome: omission, next: end}
        drink:
          on:
            RECEIVE(water): {outcome: correct, next: end}
            PRESS(bar): {do: [pump := running], next: drink}  # every press runs the pump (§2.4)
          timeout: {after: 4, outcome: incorrect, next: end}

# Issue 13 §4 (docs/experiments.md, made by benchmarks/experiments.py): magazine training ran a fixed 600
# steps, long after HEAR(pump) had become a conditioned reinforcer, and each idle press of the bar meanwhile
# counted against PRESS(bar) in HEAR(pump)'s table (§2.3). A conjunction grown later, with fresh counts, such as
# NOT(reinforced):past & PRESS(bar), then won the first creation and, being right, was never replaced (§2.6:
# with no false alarm no new predictor is made). The trainer now stops the free pumps after 30 waters, "at about
# this point in the training process" (§2.4), or at 600 steps as before.
