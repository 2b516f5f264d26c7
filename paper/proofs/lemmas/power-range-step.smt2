; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 power-range-step.smt2
; proof: lemmas
; step power-range-step: induction step of power_range: 0 <= x^t <= 1 and 0 <= x <= 1 give 0 <= x x^t <= 1
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const x Real)
(declare-const y Real)
(assert (and (>= x 0.0) (<= x 1.0))) ; [domain] 0 <= x <= 1
(assert (and (>= y 0.0) (<= y 1.0))) ; [premise: induction hypothesis] y = x^t in [0, 1]
(define-fun goal () Bool (and (>= (* x y) 0.0) (<= (* x y) 1.0)))
(assert (not goal))
(check-sat)
