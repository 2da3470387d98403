;; AMAO: manipulation of an articulated object by a dual-arm robot (PDDL+).
;; Gravity level: NoG (no gravity); formulation: Original.
;; Written for smtplan-amao from Section 3 of the AMAO paper; see domains/README.md.
(define (domain amao-nog-original)
  (:requirements :typing :fluents :time :negative-preconditions :disjunctive-preconditions)
  (:types link plane)
  (:constants h v - plane)
  (:predicates
    (connected ?l1 - link ?l2 - link)
    (affects ?l1 - link ?l2 - link)
    (in-use)
    (freeToMove ?l - link)
    (increasing_angle-robot ?l - link ?x - plane)
    (decreasing_angle-robot ?l - link ?x - plane))
  (:functions
    (angle ?l - link ?x - plane)
    (speed-i))

  ;; grasp ?l1 (kept still) and ?l2 (rotated on plane ?x); one manipulation at a time
  (:action start-increase
    :parameters (?l1 - link ?l2 - link ?x - plane)
    :precondition (and (connected ?l1 ?l2) (not (in-use))
      (freeToMove ?l1) (freeToMove ?l2))
    :effect (and (in-use) (not (freeToMove ?l1)) (not (freeToMove ?l2))
      (increasing_angle-robot ?l2 ?x)))

  (:action stop-increase
    :parameters (?l1 - link ?l2 - link ?x - plane)
    :precondition (and (connected ?l1 ?l2) (increasing_angle-robot ?l2 ?x)
      (not (freeToMove ?l1)))
    :effect (and (not (in-use)) (freeToMove ?l1) (freeToMove ?l2)
      (not (increasing_angle-robot ?l2 ?x))))

  (:process move-increase
    :parameters (?l2 - link ?x - plane)
    :precondition (increasing_angle-robot ?l2 ?x)
    :effect (increase (angle ?l2 ?x) (* #t (speed-i))))

  (:process propagate-increase
    :parameters (?l1 - link ?l2 - link ?x - plane)
    :precondition (and (increasing_angle-robot ?l1 ?x) (affects ?l1 ?l2))
    :effect (increase (angle ?l2 ?x) (* #t (speed-i))))

  ;; grasp ?l1 (kept still) and ?l2 (rotated on plane ?x); one manipulation at a time
  (:action start-decrease
    :parameters (?l1 - link ?l2 - link ?x - plane)
    :precondition (and (connected ?l1 ?l2) (not (in-use))
      (freeToMove ?l1) (freeToMove ?l2))
    :effect (and (in-use) (not (freeToMove ?l1)) (not (freeToMove ?l2))
      (decreasing_angle-robot ?l2 ?x)))

  (:action stop-decrease
    :parameters (?l1 - link ?l2 - link ?x - plane)
    :precondition (and (connected ?l1 ?l2) (decreasing_angle-robot ?l2 ?x)
      (not (freeToMove ?l1)))
    :effect (and (not (in-use)) (freeToMove ?l1) (freeToMove ?l2)
      (not (decreasing_angle-robot ?l2 ?x))))

  (:process move-decrease
    :parameters (?l2 - link ?x - plane)
    :precondition (decreasing_angle-robot ?l2 ?x)
    :effect (decrease (angle ?l2 ?x) (* #t (speed-i))))

  (:process propagate-decrease
    :parameters (?l1 - link ?l2 - link ?x - plane)
    :precondition (and (decreasing_angle-robot ?l1 ?x) (affects ?l1 ?l2))
    :effect (decrease (angle ?l2 ?x) (* #t (speed-i))))

  ;; wraparound: 360 and 0 are the same orientation; strict thresholds fire at the
  ;; crossing instant and the effect leaves the angle on the far side (no loop)
  (:event back-to-zero
    :parameters (?l - link ?x - plane)
    :precondition (> (angle ?l ?x) 360)
    :effect (and (assign (angle ?l ?x) 0)))

  (:event back-to-360
    :parameters (?l - link ?x - plane)
    :precondition (< (angle ?l ?x) 0)
    :effect (and (assign (angle ?l ?x) 360)))
)
