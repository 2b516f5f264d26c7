; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 holder-core.smt2
; proof: lemmas
; step holder-core: Hölder, one entry: |x y| <= |x| c when |y| <= c (summing over entries gives the lemma, by series_monotone)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const c Real)
(declare-const x Real)
(declare-const y Real)
(assert (<= (ite (>= y 0.0) y (- y)) c)) ; [premise: entry bound] |y_i| <= ||y||_inf = c
(define-fun goal () Bool (<= (ite (>= (* x y) 0.0) (* x y) (- (* x y))) (* (ite (>= x 0.0) x (- x)) c)))
(assert (not goal))
(check-sat)
