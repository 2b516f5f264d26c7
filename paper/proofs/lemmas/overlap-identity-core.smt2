; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 overlap-identity-core.smt2
; proof: lemmas
; step overlap-identity-core: Eq. 4.8 entrywise: min(a, b) = (a + b - |a - b|)/2
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a Real)
(declare-const b Real)
(define-fun goal () Bool (let ((a!1 (- (+ a b) (ite (>= (- a b) 0.0) (- a b) (- (- a b))))))
  (= (ite (<= a b) a b) (/ a!1 2.0))))
(assert (not goal))
(check-sat)
