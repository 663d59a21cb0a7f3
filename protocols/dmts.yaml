# yaml-language-server: $schema=../schemas/protocol.schema.json
name: dmts
title: Delayed match to sample, in four training stages
description: >
  The spatial DMTS task of Hampson, Heyser & Deadwyler (1993) as simulated by Touretzky & Saksida
  (1997, §3): two retractable switches with the water dispenser between them, a light and a
  nosepoke port on the opposite wall. A trial presents one switch (the sample); pressing it
  retracts it and lights the light; a poke at the port puts the light out and extends both
  switches; pressing the sample again runs the pump, and water follows at the dispenser.
  Rats, and the skinnerbot, learn it in stages (§3.1): magazine training, switch pressing,
  light-poke-press, then the full task with correction trials against a side bias (§4.1).
  The inter-trial interval (9 to 15 steps) outlasts every reinforcer's working-memory
  persistence, so NOT(reinforced) marks each trial's start as Figure 4's rules need.
references:
  - "Touretzky, D. S. & Saksida, L. M. (1997). Operant conditioning in skinnerbots. Adaptive Behavior 5(3/4):219-247."
  - "Hampson, R. E., Heyser, C. J. & Deadwyler, S. A. (1993). Hippocampal cell firing correlates of delayed-match-to-sample performance in the rat. Behavioral Neuroscience 107(5):715-739."
tags: [chaining, working-memory, delayed-match-to-sample, shaping, paper]

subject:
  kind: skinnerbot

box:
  locations: [sw1-loc, dispenser, sw2-loc, port-loc]
  start: port-loc
  devices:
    switch1: {states: [retracted, extended], at: sw1-loc}
    switch2: {states: [retracted, extended], at: sw2-loc}
    light: {states: [off, on], at: port-loc}
    pump: {states: [off, running], at: dispenser, reverts: {after: 1, to: off}}
  stimuli:
    SEE(switch1): switch1 = extended
    SEE(switch2): switch2 = extended
    SEE(light): light = on
    HEAR(pump): pump = running
  actions:
    GOTO(*): always
    PRESS(switch1): AT(sw1-loc) & switch1 = extended
    PRESS(switch2): AT(sw2-loc) & switch2 = extended
    POKE(poke-port): AT(port-loc)
  reinforcers:
    RECEIVE(water): {primary: true, when: pump = running, delay: 1, at: dispenser, available_for: 3}

stages:
  - name: magazine
    description: The pump runs at random times; water follows at the dispenser (§3.1, stage 1).
    trials: 10
    trial:
      phases:
        wait:
          timeout: {after: "uniform(5, 15)", next: pump}
        pump:
          enter: [pump := running]
          on:
            RECEIVE(water): {outcome: correct, next: end}
          timeout: {after: 5, outcome: omission, next: end}

  - name: switch-press
    description: One switch extends; pressing it retracts it and runs the pump (§3.1, stage 2).
    trials: 20
    trial:
      variables:
        sample: alternate(switch1, switch2)
      phases:
        present:
          enter: [$sample := extended]
          on:
            PRESS($sample): {do: [$sample := retracted, pump := running], outcome: correct, next: drink}
          timeout: {after: 60, do: [$sample := retracted], outcome: omission, next: end}
        drink: &drink
          on:
            RECEIVE(water): {next: end}
          timeout: {after: 4, next: end}
      inter_trial: &iti uniform(9, 15)

  - name: light-poke
    description: >
      The light comes on; a poke at the port puts it out and extends both switches; pressing
      either runs the pump (§3.1, stage 3).
    trials: 20
    trial:
      phases:
        light:
          enter: [light := on]
          on:
            POKE(poke-port): {do: [light := off, switch1 := extended, switch2 := extended], next: choose}
          timeout: {after: 60, do: [light := off], outcome: omission, next: end}
        choose:
          on:
            PRESS(switch1): &pay {do: [switch1 := retracted, switch2 := retracted, pump := running], outcome: correct, next: drink}
            PRESS(switch2): *pay
          timeout: &withdraw {after: 60, do: [switch1 := retracted, switch2 := retracted], outcome: omission, next: end}
        drink: *drink
      inter_trial: *iti

  - name: delayed-match
    description: >
      The full task (§3.1, stage 4). Samples alternate; when the subject's recent choices favour
      one switch more than 2:1, a correction trial presents only the correct switch in the match
      phase (§4.1).
    trials: 120
    correction: {variable: sample, window: 10, bias_ratio: 2, sample: under-chosen}
    trial:
      variables:
        sample: alternate(switch1, switch2)
        other: other($sample)
      phases:
        sample:
          enter: [$sample := extended]
          on:
            PRESS($sample): {do: [$sample := retracted, light := on], next: delay}
          timeout: {after: 60, do: [$sample := retracted], outcome: omission, next: end}
        delay:
          on:
            POKE(poke-port):
              times: 1
              do: [light := off, $sample := extended, $other := extended unless $correction]
              next: match
          timeout: {after: 60, do: [light := off], outcome: omission, next: end}
        match:
          on:
            PRESS($sample):
              {do: [switch1 := retracted, switch2 := retracted, pump := running], outcome: correct, choice: $sample, next: drink}
            PRESS($other):
              {do: [switch1 := retracted, switch2 := retracted], outcome: incorrect, choice: $other, next: end}
          timeout: *withdraw
        drink: *drink
      inter_trial: *iti
