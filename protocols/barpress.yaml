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
  stops drinking. Both stages' ends changed in issue 13 §4: see the note at the end of the file.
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
    criterion: {reinforcers: 20}  # or after 600 steps; issue 13 §4, see the note at the end

  - name: bar-press
    description: >
      No more free pumps: only a press of the bar runs the pump (§2.4). Each press is a trial,
      correct when the water is collected, incorrect when it is left. It ends at 18 of the last 20 and 80 waters
      (issue 13 §4); below 3 of the last 10 the subject has lost the magazine habit: back to stage 1.
    trials: 150
    steps: 6000
    criterion: {accuracy: 0.9, window: 20, reinforcers: 80}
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

# Issue 13 §4 (docs/experiments.md, made by benchmarks/experiments.py), two changes so that this is the
# experiment of §2.4-§2.5:
# - Magazine training ran a fixed 600 steps, long after HEAR(pump) had become a conditioned reinforcer,
#   and each idle press of the bar meanwhile counted against PRESS(bar) in HEAR(pump)'s table (§2.3), so
#   a fresher conjunction with extra terms (NOT(reinforced):past & PRESS(bar)) won the first creation and,
#   being right, was never replaced (§2.6: with no false alarm no new predictor is made). The trainer now
#   stops the free pumps after 20 waters, "at about this point in the training process" (§2.4).
# - The bar-press stage ended at its first 18 of 20, after 20 presses, when the first right rules were a
#   few applications old, before rule 3 (§2.6, at least 10 applications of both) could prune extra terms.
#   It now also waits for 80 waters, a shuttle between the bar and the dispenser long enough for it (§2.5).
