; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 12-sharp-chain.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 12-sharp-chain: V_s - V_hat_s <= R_MAX/(1-gamma) - (R_MAX - eps_R)/(1 - max(0, b)), and by symmetry of the premises |V_s - V_hat_s| too
; lemmas: bellman, symmetric_premises
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const B Real) ; the sharp form
(declare-const R_MAX Real) ; option rewards lie in [0, R_MAX]
(declare-const S1 Real) ; the series on line 1 of the mirrored chain
(declare-const S2 Real) ; the series on line 2 of the mirrored chain
(declare-const S3 Real) ; the series on line 3 of the mirrored chain
(declare-const b Real) ; gamma - (|S| - 1) eps_T
(declare-const bp Real) ; max(0, gamma - (|S| - 1) eps_T)
(declare-const d Real) ; V_s - V_hat_s
(declare-const eps_R Real) ; option reward error
(declare-const eps_T Real) ; per-entry error of Eq. B.1
(declare-const gamma Real) ; discount (0 < gamma < 1)
(declare-const n Int) ; |S|, the number of abstract states
(assert (= d S1)) ; [lemma: bellman] the value as the series of multi-time rows
(assert (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
  (= b a!1))) ; [definition: b]
(assert (= bp (ite (>= b 0.0) b 0.0))) ; [definition: max(0, b)]
(assert (= B (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) (- 1.0 bp))))) ; [definition: the sharp form]
(assert (<= S1 S2)) ; [step: 08-mirrored-chain]
(assert (<= S2 S3)) ; [step: 09-overlap-bound]
(assert (= S3 B)) ; [step: 10-geometric-sums]
(assert (<= (- d) B)) ; [lemma: symmetric_premises] the chain for (M_hat, M)
(define-fun goal () Bool (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
(let ((a!2 (/ (- R_MAX eps_R) (- 1.0 (ite (>= a!1 0.0) a!1 0.0)))))
  (<= (ite (>= d 0.0) d (- d)) (- (/ R_MAX (- 1.0 gamma)) a!2)))))
(assert (not goal))
(check-sat)
