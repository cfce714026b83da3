; The push domain of mmrf: the blocks domain (pddl/blocks.pddl) with the paper's second kind of
; subtask, push (Lin et al., RA-L 2024, Section III-C, Fig. 3b): the gripper slides a block
; across the table into a region. Blocks too large for the open fingers (8 cm) cannot be picked:
; the TAMP Solver states graspable for every block that fits, and only those are picked; the
; others are pushed. A push moves only a block that rests on the table with nothing on it; what
; the pushed block obstructed is clear afterwards, as after a pick.
; clear, obstructs and graspable are the TAMP Solver's own facts (see pddl/blocks.pddl).
(define (domain mmrf-push)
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
    (obstructs ?x - block ?s - surface) ; solver: a sampler found ?x in the way of ?s
    (graspable ?b - block))             ; solver: ?b fits between the open fingers

  (:action move_free
    :parameters (?b - block)
    :precondition (and (hand-empty) (graspable ?b))
    :effect (and (forall (?o - surface) (not (gripper-on ?o)))
                 (gripper-on ?b)))

  (:action pick
    :parameters (?b - block)
    :precondition (and (hand-empty) (gripper-on ?b) (clear ?b) (graspable ?b))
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
                 (not (gripper-on ?t))))

  (:action push
    :parameters (?b - block ?r - region)
    :precondition (and (hand-empty) (on-table ?b) (clear ?b) (not (graspable ?b))
                       (not (in ?b ?r)))
    :effect (and (in ?b ?r)
                 (forall (?o - region) (when (not (= ?o ?r)) (not (in ?b ?o))))
                 (forall (?o - surface) (not (gripper-on ?o)))
                 ; pushed away, ?b is no longer in the way of what it obstructed (as a pick)
                 (forall (?s - surface) (when (obstructs ?b ?s) (not (obstructs ?b ?s))))
                 (forall (?s - surface)
                   (when (and (obstructs ?b ?s)
                              (forall (?x - block)
                                (or (= ?x ?b) (and (not (obstructs ?x ?s)) (not (on ?x ?s))))))
                     (clear ?s))))))
