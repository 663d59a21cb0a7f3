# yaml-language-server: $schema=../schemas/protocol.schema.json
name: magazine
title: Magazine training alone
description: >
  The first stage of the DMTS training (Touretzky & Saksida 1997, §3.1 stage 1), run by itself:
  the box of the DMTS task with only its water pump working. The trainer runs the pump at random
  times; water follows at the dispenser the step after the pump is heard and stays there for
  three steps. Because the pump can be heard anywhere in the box (§2.1.1), the trainer waits
  until the rat is at a randomly chosen place away from the dispenser (for at most ten steps)
  before running it, so the pump is heard from every part of the box. Over 30 trials the subject
  should pass through the sequence of §2.3, RECEIVE(water) ← GOTO(dispenser), then
  RECEIVE(water) ← HEAR(pump), and end with RECEIVE(water) ← HEAR(pump) & GOTO(dispenser).
references:
  - "Touretzky, D. S. & Saksida, L. M. (1997). Operant conditioning in skinnerbots. Adaptive Behavior 5(3/4):219-247."
tags: [magazine-training, conditioned-reinforcer, paper]

subject:
  kind: skinnerbot

box:
  locations: [sw1-loc, dispenser, sw2-loc, port-loc]
  start: port-loc
  devices:
    pump:
      states: [off, running]
      at: dispenser
      reverts: {after: 1, to: off}
      description: The water pump; it runs for one step when the trainer triggers it.
  stimuli:
    HEAR(pump): pump = running
  actions:
    GOTO(*): always
  reinforcers:
    RECEIVE(water): {primary: true, when: pump = running, delay: 1, at: dispenser, available_for: 3}

stages:
  - name: magazine
    description: >
      The pump runs at random times, on average ten steps after the last trial ended (a
      geometric wait), once the subject is at the randomly chosen place away from the dispenser
      (§3.1, stage 1; §2.3).
    trials: 30
    trial:
      variables:
        away: random(sw1-loc, sw2-loc, port-loc)
      phases:
        wait:
          timeout: {after: "geometric(0.1)", next: ready}
        ready:
          description: The trainer waits for the subject to be at $away, or ten steps at most.
          when:
            - {if: AT($away), next: pump}
          timeout: {after: 10, next: pump}
        pump:
          enter: [pump := running]
          on:
            RECEIVE(water): {outcome: correct, next: end}
          timeout: {after: 5, outcome: omission, next: end}
      inter_trial: uniform(3, 8)
