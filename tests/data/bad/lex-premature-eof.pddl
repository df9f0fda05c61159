; expect 31 7:28 unterminated list
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips)
  (:predicates (p) (q))
  (:action a :parameters ()
    :precondition (and (p) (q