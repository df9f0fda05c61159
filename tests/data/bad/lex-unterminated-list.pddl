; expect 31 6:3 unterminated list
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips)
  (:predicates (p))
  (:action a :parameters ()
    :effect (p)
