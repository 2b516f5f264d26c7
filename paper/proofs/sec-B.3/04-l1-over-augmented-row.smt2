; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 04-l1-over-augmented-row.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 04-l1-over-augmented-row: second display: ||P_s - P_hat_s||_1 over S + s_x is at most 2 (|S| - 1) eps_T
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const L1 Real) ; ||P^o_s - P^o_hat_s||_1 over S + s_x
(declare-const eps_T Real) ; per-entry error of Eq. B.1
(declare-const n Int) ; |S|, the number of abstract states
(declare-const off Real) ; sum_{s' in S} |P^o_{s,s'} - P^o_hat_{s,s'}| (the diagonal term is 0)
(declare-const x Real) ; P^o_{s,s_x}
(declare-const xh Real) ; P^o_hat_{s,s_x}
(assert (let ((a!1 (+ off (ite (>= (- x xh) 0.0) (- x xh) (- xh x)))))
  (= L1 a!1))) ; [definition: split off the s_x term]
(assert (let ((a!1 (<= (ite (>= (- x xh) 0.0) (- x xh) (- xh x))
               (* (to_real (- n 1)) eps_T)))
      (a!2 (<= off (* (to_real (- n 1)) eps_T))))
  (and a!1 a!2))) ; [step: 03-count]
(define-fun goal () Bool (let ((a!1 (* (to_real (* 2 (- n 1))) eps_T)))
  (<= L1 a!1)))
(assert (not goal))
(check-sat)
