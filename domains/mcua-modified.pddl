;; AMAO: manipulation of an articulated object by a dual-arm robot (PDDL+).
;; Gravity level: MCUA (uniformly accelerated circular motion); formulation: Modified.
;; Written for smtplan-amao from Section 3 of the AMAO paper; see domains/README.md.
(define (domain amao-mcua-modified)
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
    (wrap-ready ?l - link ?x - plane)
    (reset-ready ?l - link))
  (:functions
    (angle ?l - link ?x - plane)
    (speed-i)
    (gspeed ?l - link)
    (accel-g))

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

  ;; wraparound: 360 and 0 are the same orientation; each event also consumes the
  ;; token (wrap-ready ?l ?x), which wrap-reset restores at once (Modified formulation)
  (:event back-to-zero
    :parameters (?l - link ?x - plane)
    :precondition (and (wrap-ready ?l ?x) (> (angle ?l ?x) 360))
    :effect (and (assign (angle ?l ?x) 0) (not (wrap-ready ?l ?x))))

  (:event back-to-360
    :parameters (?l - link ?x - plane)
    :precondition (and (wrap-ready ?l ?x) (< (angle ?l ?x) 0))
    :effect (and (assign (angle ?l ?x) 360) (not (wrap-ready ?l ?x))))

  (:event wrap-reset
    :parameters (?l - link ?x - plane)
    :precondition (not (wrap-ready ?l ?x))
    :effect (and (wrap-ready ?l ?x)))

  ;; gravity on the vertical plane: a free link turns toward the rest position
  ;; (0 = 360) at the gravity speed, away from the unstable 180
  (:process gravity-increase
    :parameters (?l - link)
    :precondition (and (freeToMove ?l) (> (angle ?l v) 180) (< (angle ?l v) 360))
    :effect (increase (angle ?l v) (* #t (gspeed ?l))))

  (:process gravity-decrease
    :parameters (?l - link)
    :precondition (and (freeToMove ?l) (> (angle ?l v) 0) (< (angle ?l v) 180))
    :effect (decrease (angle ?l v) (* #t (gspeed ?l))))

  ;; the turn of ?l1 under gravity carries the free links it affects, unless at rest
  (:process propagate-gravity-increase
    :parameters (?l1 - link ?l2 - link)
    :precondition (and (affects ?l1 ?l2) (freeToMove ?l1) (> (angle ?l1 v) 180) (< (angle ?l1 v) 360)
      (freeToMove ?l2) (> (angle ?l2 v) 0) (< (angle ?l2 v) 360))
    :effect (increase (angle ?l2 v) (* #t (gspeed ?l1))))

  ;; the turn of ?l1 under gravity carries the free links it affects, unless at rest
  (:process propagate-gravity-decrease
    :parameters (?l1 - link ?l2 - link)
    :precondition (and (affects ?l1 ?l2) (freeToMove ?l1) (> (angle ?l1 v) 0) (< (angle ?l1 v) 180)
      (freeToMove ?l2) (> (angle ?l2 v) 0) (< (angle ?l2 v) 360))
    :effect (decrease (angle ?l2 v) (* #t (gspeed ?l1))))

  ;; uniformly accelerated motion: the link's speed grows while gravity acts on it
  (:process accelerate
    :parameters (?l - link)
    :precondition (and (freeToMove ?l)
      (or (and (> (angle ?l v) 180) (< (angle ?l v) 360)) (and (> (angle ?l v) 0) (< (angle ?l v) 180))))
    :effect (increase (gspeed ?l) (* #t (accel-g))))

  ;; when gravity stops acting (grasped, at rest, or at 180) the speed goes back to 0
  (:event reset-speed
    :parameters (?l - link)
    :precondition (and (reset-ready ?l) (> (gspeed ?l) 0)
      (or (not (freeToMove ?l)) (<= (angle ?l v) 0) (>= (angle ?l v) 360)
          (= (angle ?l v) 180)))
    :effect (and (assign (gspeed ?l) 0) (not (reset-ready ?l))))

  (:event speed-reset-ready
    :parameters (?l - link)
    :precondition (not (reset-ready ?l))
    :effect (and (reset-ready ?l)))
)
