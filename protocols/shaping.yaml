# yaml-language-server: $schema=../schemas/protocol.schema.json
name: shaping
title: Shaping a lever press by hand, then handing it over to the lever
description: >
  A new behaviour trained from scratch by a person, as the trainer of Touretzky & Saksida's robot
  did with a radio trackball's button (§4.2) and as students do with Sniffy the Virtual Rat. The
  skinnerbot knows nothing of the lever: it wanders between four places and grooms. In the first
  stage nothing happens unless the person presses "reinforce now" (skinnerlab train, key r): the
  trainer's reward SENSE(reward) is received the step after the action it rewards (§4.2: an action
  at t is rewarded at t+1). Reward going to the lever, then every press, and the bot learns
  SENSE(reward) ← PRESS(lever) (and CAN(PRESS(lever)) ← AT(lever-side):fut to get there). When it
  presses on its own, press "next stage" (key n): in the second stage the lever itself delivers the
  reward for every press (FR1), and the session's response rate shows what was shaped. Replayed
  without a person (skinnerlab run, no --trainer-script), the first stage passes without a reward.
references:
  - "Touretzky, D. S. & Saksida, L. M. (1997). Operant conditioning in skinnerbots. Adaptive Behavior 5(3/4):219-247."
  - "Krames, L., Graham, J. & Alloway, T. (1994). Sniffy the virtual rat. Behav. Res. Methods 26:161-165."
tags: [shaping, trainer-reward, by-hand, free-operant]

subject:
  kind: skinnerbot
  persistence: {PRESS: 8, SENSE: 6}
  exploration: 0.1

box:
  locations: [nest, centre, wall, lever-side]
  start: nest
  devices:
    button:
      states: [idle, reward]
      reverts: {after: 1, to: idle}
      description: The trainer's button; pressed ("reinforce now"), it signals a reward for one step.
  stimuli: {}
  actions:
    GOTO(*): always
    PRESS(lever): AT(lever-side)
    GROOM(fur): always
  reinforcers:
    SENSE(reward): {primary: true, when: button = reward, delay: 0, trainer: true}

stages:
  - name: by-hand
    description: >
      The person's stage: no contingency but the person's "reinforce now". It ends when the person
      says (next stage), or after 3000 steps.
    trainer: manual
    steps: 3000

  - name: on-its-own
    description: The lever now rewards every press by itself (FR1) for a session of 300 steps.
    steps: 300
    schedule:
      PRESS(lever): FR1
      reinforce: [button := reward]
