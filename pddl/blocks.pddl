; The blocks domain of mmrf: stack and rearrange share it (Lin et al., RA-L 2024, Section IV-A).
;
; Actions are the four subtask types; place comes in three forms, one per kind of surface.
; The State Evaluator has a rule for every predicate but two, clear and obstructs, which are the
; TAMP Solver's own bookkeeping and never part of a subtask's L_P or L_E: so the logic level of a
; subtask deliberately leaves out "nothing stands on the target", and the geometry (the Subtask
; Planner) must find that. The solver states clear for every surface nothing is known to stand on,
; and obstructs when a sampler finds a block in the way of a grasp or a placement, so the next
; search plans to move that block first. A place adds no gripper-on for the block it leaves
; the gripper above: the Subtask Scheduler's add-only update would take it for the next
; move_hold's effect.
(define (domain mmrf-blocks)
  (:requirements :strips :typing :equality :negative-preconditions :disjunctive-preconditions
                 :universal-preconditions :conditional-effects)
  (:types surface - object
          block region table - surface)
  (:constants table - table)
  (:predicates
    (holding ?b - block)                ; the gripper holds ?b
    (hand-empty)                        ; the gripper holds nothing
    (gripper-on ?s - surface)           ; the gripper is above ?s, ready to descend
    (on ?b - block ?s - block)          ; ?b rests on ?s
    (in ?b - block ?r - region)         ; ?b rests on the table inside ?r
    (on-table ?b - block)               ; ?b rests on the table
    (clear ?s - surface)                ; solver: nothing known in the way of ?s
    (obstructs ?x - block ?s - surface)) ; solver: a sampler found ?x in the way of ?s

  (:action move_free
    :parameters (?b - block)
    :precondition (hand-empty)
    :effect (and (forall (?o - surface) (not (gripper-on ?o)))
                 (gripper-on ?b)))

  (:action pick
    :parameters (?b - block)
    :precondition (and (hand-empty) (gripper-on ?b) (clear ?b))
    :effect (and (holding ?b) (not (hand-empty)) (not (on-table ?b))
                 (forall (?s - block) (when (on ?b ?s) (not (on ?b ?s))))
                 (forall (?r - region) (not (in ?b ?r)))
                 (forall (?s - surface) (when (obstructs ?b ?s) (not (obstructs ?b ?s))))
                 ; what ?b stood on or was in the way of is clear once nothing else is:
                 ; no other block in its way, and none standing on it
                 (forall (?s - surface)
                   (when (and (or (on ?b ?s) (obstructs ?b ?s))
                              (forall (?x - block)
                                (or (= ?x ?b) (and (not (obstructs ?x ?s)) (not (on ?x ?s))))))
                     (clear ?s)))))

  (:action move_hold
    :parameters (?b - block ?s - surface)
    :precondition (and (holding ?b) (not (= ?b ?s)))
    :effect (and (forall (?o - surface) (not (gripper-on ?o)))
                 (gripper-on ?s)))

  (:action place
    :parameters (?b - block ?s - block)
    :precondition (and (holding ?b) (gripper-on ?s) (clear ?s) (not (= ?b ?s)))
    :effect (and (on ?b ?s) (not (clear ?s)) (clear ?b) (hand-empty) (not (holding ?b))
                 (not (gripper-on ?s))))

  (:action place_in
    :parameters (?b - block ?r - region)
    :precondition (and (holding ?b) (gripper-on ?r) (clear ?r))
    :effect (and (in ?b ?r) (on-table ?b) (clear ?b) (hand-empty) (not (holding ?b))
                 (not (gripper-on ?r))))

  (:action place_on_table
    :parameters (?b - block ?t - table)
    :precondition (and (holding ?b) (gripper-on ?t))
    :effect (and (on-table ?b) (clear ?b) (hand-empty) (not (holding ?b))
                 (not (gripper-on ?t)))))
