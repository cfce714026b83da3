; Blocks world in MMRF's vocabulary: the four subtask types as actions and only predicates the
; State Evaluator has a rule for.
(define (domain mmrf-blocks)
  (:requirements :strips :typing :negative-preconditions :equality :existential-preconditions
                 :conditional-effects)
  (:types surface - object
          block region - surface)
  (:predicates
    (holding ?b - block)
    (hand-empty)
    (gripper-on ?s - surface)
    (on ?top - block ?bottom - block)
    (in ?b - block ?r - region)
    (on-table ?b - block))

  ; move the empty gripper above a block
  (:action move_free
    :parameters (?to - block)
    :precondition (and (hand-empty) (not (gripper-on ?to)))
    :effect (and (forall (?s - surface) (not (gripper-on ?s))) (gripper-on ?to)))

  (:action pick
    :parameters (?b - block)
    :precondition (and (hand-empty) (gripper-on ?b)
                       (not (exists (?other - block) (on ?other ?b))))
    :effect (and (holding ?b) (not (hand-empty)) (not (on-table ?b))
                 (forall (?below - block) (not (on ?b ?below)))
                 (forall (?r - region) (not (in ?b ?r)))))

  (:action move_hold
    :parameters (?b - block ?to - surface)
    :precondition (and (holding ?b) (not (= ?b ?to)))
    :effect (and (forall (?s - surface) (not (gripper-on ?s))) (gripper-on ?to)))

  (:action place
    :parameters (?b - block ?on - surface)
    :precondition (and (holding ?b) (gripper-on ?on)
                       (not (exists (?other - block) (on ?other ?on))))
    :effect (and (not (holding ?b)) (hand-empty)
                 (when (exists (?x - block) (= ?x ?on)) (on ?b ?on))
                 (when (exists (?x - region) (= ?x ?on)) (and (in ?b ?on) (on-table ?b))))))
