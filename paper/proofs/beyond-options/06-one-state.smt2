; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 06-one-state.smt2
; proof: beyond-options (claims: beyond-options)
; step 06-one-state: with |S| = 1 a zero-diagonal option cannot move: V = R, V_hat = R_hat, and the supremum is eps_R (attained)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const R_MAX Real) ; option reward bound
(declare-const eps_R Real) ; reward error
(declare-const x Real) ; R - R_hat
(assert (and (>= eps_R 0.0) (<= eps_R R_MAX) (> R_MAX 0.0))) ; [domain] 0 <= eps_R <= R_MAX
(assert (<= (ite (>= x 0.0) x (- x)) eps_R)) ; [premise: Eq. B.1] x = R_s - R_hat_s
(define-fun goal () Bool (let ((a!1 (ite (>= (- R_MAX (- R_MAX eps_R)) 0.0)
                (- R_MAX (- R_MAX eps_R))
                (- (- R_MAX (- R_MAX eps_R))))))
  (and (<= (ite (>= x 0.0) x (- x)) eps_R) (= a!1 eps_R))))
(assert (not goal))
(check-sat)
