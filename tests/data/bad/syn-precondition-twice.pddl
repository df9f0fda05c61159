; expect 31 7:5 ':precondition' given twice
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips)
  (:predicates (p))
  (:action a :parameters () :precondition (p)
    :precondition (p) :effect (not (p))))
