; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-min-of-factors.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 03-min-of-factors: line 3 >= line 4 (termwise): min(A p, A_hat p_hat) >= min(m p, m p_hat) with m = min(A, A_hat), all factors non-negative
; lemmas: series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (>= N3 N4)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const A Real) ; P^t_{s0,s}
(declare-const Ah Real) ; P_hat^t_{s0,s}
(declare-const p Real) ; P_{s,s'}
(declare-const ph Real) ; P_hat_{s,s'}
(assert (and (>= A 0.0) (>= Ah 0.0) (>= p 0.0) (>= ph 0.0))) ; [domain] probabilities are non-negative
(define-fun goal () Bool (let ((a!1 (<= (* (ite (<= A Ah) A Ah) p) (* (ite (<= A Ah) A Ah) ph))))
(let ((a!2 (ite a!1 (* (ite (<= A Ah) A Ah) p) (* (ite (<= A Ah) A Ah) ph))))
  (>= (ite (<= (* A p) (* Ah ph)) (* A p) (* Ah ph)) a!2))))
(assert (not goal))
(check-sat)
