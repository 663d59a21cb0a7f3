# yaml-language-server: $schema=../schemas/protocol.schema.json
name: toysort
title: Amelia sorts toys by colour, in three stages
description: >
  The robot experiment of Touretzky & Saksida (1997, §4.2): the RWI B21 robot Amelia learns to
  sort pink and green dog toys into recycling bins, rewarded by a human trainer's button press.
  The platform where toys are presented is loc2, with loc1 to its left and loc3 to its right.
  Stage 1: one bin at loc1, pink toys one at a time, reward for dropping the toy in the bin.
  Stage 2: the bin moved to loc3, green toys, reward again for dropping in it. Stage 3: bins on
  both sides and pink and green toys alternately; only pink in the left bin and green in the
  right bin are rewarded, which the paper's robot learnt as SENSE(reward) ← HOLDING(pink-toy) &
  DROP-AT(loc1) and SENSE(reward) ← HOLDING(green-toy) & DROP-AT(loc3). The trainer's reward is
  the primary reinforcer SENSE(reward), felt the step after the rewarded action (§4.2: an action
  at t must be rewarded at t+1), so the trainer's button is a device that shows 'reward' for one
  step and the reinforcer has no delay and no place. Changed in issue 13 §4
  (docs/experiments.md): (1) DROP-AT(loc1) was available only at loc1, so the impasse at the
  platform made CAN(DROP-AT(loc1)) a goal, learned in stage 1 as CAN(DROP-AT(loc1)) ← GOTO(loc1) &
  HOLDING(pink-toy) (every toy was pink): the robot came to stage 3 already sorting by colour,
  against §4.2 ("had not learned to make discriminations based on color or location"), and the
  SENSE(reward) rules were never wrong enough to be refined. In §4.2 the robot "decides at time t
  to lower its gripper and drop a pink toy in the bin to its left": DROP-AT(x) is now one action,
  available wherever the robot holds a toy and bin x is there. (2) The sorting stage ended at
  its first 18 of 20, after 20 trials, before the errors that create new predictors (§2.6) had
  happened; it now runs 60 trials.
references:
  - "Touretzky, D. S. & Saksida, L. M. (1997). Operant conditioning in skinnerbots. Adaptive Behavior 5(3/4):219-247."
tags: [robot, discrimination, trainer-reward, shaping, paper]

subject:
  kind: skinnerbot
  persistence: {HOLDING: 6, DROP-AT: 8, PICK-UP: 8, SENSE: 6}  # the gripper's actions are rare, like PRESS
  exploration: 0.15

box:
  locations: [loc1, loc2, loc3]
  start: loc2
  devices:
    bin-left:
      states: [absent, present]
      initial: present
      at: loc1
      description: The recycling bin to the left of the platform; there from the first stage.
    bin-right:
      states: [absent, present]
      at: loc3
      description: The recycling bin to the right of the platform.
    platform:
      states: [empty, pink-toy, green-toy]
      at: loc2
      description: Where the trainer presents a toy.
    gripper:
      states: [empty, pink-toy, green-toy]
      description: What the robot holds.
    trainer:
      states: [idle, reward]
      reverts: {after: 1, to: idle}
      description: The trainer's radio trackball button; pressed, it signals a reward for one step.
  stimuli:
    SEE(pink-toy): platform = pink-toy
    SEE(green-toy): platform = green-toy
    SEE(left-bin): bin-left = present
    SEE(right-bin): bin-right = present
    HOLDING(pink-toy): gripper = pink-toy
    HOLDING(green-toy): gripper = green-toy
  actions:
    GOTO(*): always
    PICK-UP(toy): AT(loc2) & platform != empty & gripper = empty
    DROP-AT(loc1): bin-left = present & gripper != empty  # into the bin to its left, from where it stands (§4.2)
    DROP-AT(loc3): bin-right = present & gripper != empty
  reinforcers:
    SENSE(reward): {primary: true, when: trainer = reward, delay: 0}

stages:
  - name: pink-left
    description: One bin, to the left of the platform; pink toys one at a time; dropping one in the bin is rewarded (§4.2, stage 1).
    trials: 15
    trial:
      phases:
        present:
          enter: [bin-left := present, bin-right := absent, platform := pink-toy]
          on:
            PICK-UP(toy): {do: [platform := empty, gripper := pink-toy], next: carry}
        carry:
          on:
            DROP-AT(loc1): {do: [gripper := empty, trainer := reward], outcome: correct, next: end}
      max_steps: 40
      at_end: &tidy [platform := empty, gripper := empty]
      inter_trial: &iti uniform(2, 5)

  - name: green-right
    description: The bin moved to the right of the platform; green toys; dropping one in the bin is rewarded (§4.2, stage 2).
    trials: 15
    trial:
      phases:
        present:
          enter: [bin-left := absent, bin-right := present, platform := green-toy]
          on:
            PICK-UP(toy): {do: [platform := empty, gripper := green-toy], next: carry}
        carry:
          on:
            DROP-AT(loc3): {do: [gripper := empty, trainer := reward], outcome: correct, next: end}
      max_steps: 40
      at_end: *tidy
      inter_trial: *iti

  - name: sort
    description: >
      Bins on both sides; pink and green toys alternately; only a pink toy in the left bin
      (loc1) or a green toy in the right bin (loc3) is rewarded (§4.2, stage 3). 60 toys, so
      that the errors that make new predictors (§2.6) have time to happen.
    trials: 60
    trial:
      variables:
        colour: alternate(pink-toy, green-toy)
      phases:
        present:
          enter: [bin-left := present, bin-right := present, platform := $colour]
          on:
            PICK-UP(toy): {do: [platform := empty, gripper := $colour], next: carry}
        carry:
          on:
            DROP-AT(loc1):
              - if: $colour = pink-toy
                do: [gripper := empty, trainer := reward]
                outcome: correct
                next: end
              - do: [gripper := empty]
                outcome: incorrect
                next: end
            DROP-AT(loc3):
              - if: $colour = green-toy
                do: [gripper := empty, trainer := reward]
                outcome: correct
                next: end
              - do: [gripper := empty]
                outcome: incorrect
                next: end
      max_steps: 40
      at_end: *tidy
      inter_trial: *iti
