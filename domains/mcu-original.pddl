;; AMAO: manipulation of an articulated object by a dual-arm robot (PDDL+).
;; Gravity level: MCU (uniform circular motion); formulation: Original.
;; Written for smtplan-amao from Section 3 of the AMAO paper; see domains/README.md.
(define (domain amao-mcu-original)
  (:requirements :typing :fluents :time :negative-preconditions :disjunctive-preconditions)
  (:types link plane)
  (:constants h v - plane)
  (:predicates
    (connected ?l1 - link ?l2 - link)
    (affects ?l1 - link ?l2 - link)
    (in-use)
    (freeToMove ?l - link)
    (increasing_angle-robot ?l - link ?x - plane)
    (decreasing_angle-robot ?l - link ?x - plane)
    (increasing_angle-gravity ?l - link)
    (decreasing_angle-gravity ?l - link))
  (:functions
    (angle ?l - link ?x - plane)
    (speed-i)
    (speed-g))

  ;; grasp ?l1 (kept still) and ?l2 (rotated on plane ?x); one manipulation at a time
  (:action start-increase
    :parameters (?l1 - link ?l2 - link ?x - plane)
    :precondition (and (connected ?l1 ?l2) (not (in-use))
      (freeToMove ?l1) (freeToMove ?l2))
    :effect (and (in-use) (not (freeToMove ?l1)) (not (freeToMove ?l2))
      (increasing_angle-robot ?l2 ?x)
      (not (increasing_angle-gravity ?l1)) (not (decreasing_angle-gravity ?l1))
      (not (increasing_angle-gravity ?l2)) (not (decreasing_angle-gravity ?l2))))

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
      (decreasing_angle-robot ?l2 ?x)
      (not (increasing_angle-gravity ?l1)) (not (decreasing_angle-gravity ?l1))
      (not (increasing_angle-gravity ?l2)) (not (decreasing_angle-gravity ?l2))))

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

  ;; gravity on the vertical plane: a free link turns toward the rest position
  ;; (0 = 360) at the gravity speed, away from the unstable 180
  (:process gravity-increase
    :parameters (?l - link)
    :precondition (and (freeToMove ?l) (> (angle ?l v) 180) (< (angle ?l v) 360))
    :effect (and (increase (angle ?l v) (* #t (speed-g)))
      (increasing_angle-gravity ?l)))

  (:process gravity-decrease
    :parameters (?l - link)
    :precondition (and (freeToMove ?l) (> (angle ?l v) 0) (< (angle ?l v) 180))
    :effect (and (decrease (angle ?l v) (* #t (speed-g)))
      (decreasing_angle-gravity ?l)))

  ;; the turn of ?l1 under gravity carries the free links it affects, unless at rest
  (:process propagate-gravity-increase
    :parameters (?l1 - link ?l2 - link)
    :precondition (and (affects ?l1 ?l2) (freeToMove ?l1) (> (angle ?l1 v) 180) (< (angle ?l1 v) 360)
      (freeToMove ?l2) (> (angle ?l2 v) 0) (< (angle ?l2 v) 360))
    :effect (increase (angle ?l2 v) (* #t (speed-g))))

  ;; the turn of ?l1 under gravity carries the free links it affects, unless at rest
  (:process propagate-gravity-decrease
    :parameters (?l1 - link ?l2 - link)
    :precondition (and (affects ?l1 ?l2) (freeToMove ?l1) (> (angle ?l1 v) 0) (< (angle ?l1 v) 180)
      (freeToMove ?l2) (> (angle ?l2 v) 0) (< (angle ?l2 v) 360))
    :effect (decrease (angle ?l2 v) (* #t (speed-g))))
)
