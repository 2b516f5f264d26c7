; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 11-witness-values.smt2
; proof: sec-B.2-tight (claims: sec-B.2-tight)
; step 11-witness-values: the pair's values (induction on the steps to go, from n = 0 where all values are 0): V(s1) = n, V_hat(s1) = (1 - eps_R) G_n
; lemmas: bellman, geometric_finite, induction
; termwise: the goal holds for the generic term; lemma induction gives the sums: (and (= Vn n) (= Wn (* (- 1.0 eps_R) Gn)))
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const Gn Real) ; sum_{t<n} q^t
(declare-const Gn1 Real) ; sum_{t<n+1} q^t = 1 + q G_n
(declare-const Vn Real) ; V(s1) with n steps to go
(declare-const Vn1 Real) ; V(s1) with n + 1 steps to go
(declare-const Wn Real) ; V_hat(s1) with n steps to go
(declare-const Wn1 Real) ; V_hat(s1) with n + 1 steps to go
(declare-const eps_R Real) ; sup reward error at every step
(declare-const eps_T Real) ; L1 transition error at every step
(declare-const n Real) ; steps to go
(declare-const q Real) ; 1 - eps_T/2
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1
(assert (= q (- 1.0 (/ eps_T 2.0)))) ; [definition: q]
(assert (and (= Vn n) (= Wn (* (- 1.0 eps_R) Gn)))) ; [premise: induction hypothesis]
(assert (and (= Vn1 (+ 1.0 Vn)) (= Wn1 (+ (- 1.0 eps_R) (* q Wn))))) ; [lemma: bellman] s1 loops with reward 1 in M; in M_hat it pays 1 - eps_R and leaks eps_T/2 to s2, whose value is 0
(assert (= Gn1 (+ 1.0 (* q Gn)))) ; [lemma: geometric_finite] G_{n+1} = 1 + q G_n
(define-fun goal () Bool (and (= Vn1 (+ n 1.0)) (= Wn1 (* (- 1.0 eps_R) Gn1))))
(assert (not goal))
(check-sat)
